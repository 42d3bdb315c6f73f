#include "sim/hand_rig.h"

#include <string>

#include "sim/input_error.h"

namespace handloop::sim {
namespace {

constexpr double kMinBoneLengthMm = 1.0;

// Component of direction orthogonal to axis (axis is unit), normalised.
Eigen::Vector3d OrthogonalTo(const Eigen::Vector3d& direction, const Eigen::Vector3d& axis) {
  return (direction - direction.dot(axis) * axis).normalized();
}

// Rotation axis that turns a bone pointing along `bone` toward `toward` for a positive
// angle: with a = bone x toward (both unit, orthogonal), a x bone = toward. A bone
// (nearly) parallel to `toward` has no such axis.
Eigen::Vector3d AxisTurning(const Eigen::Vector3d& bone, const Eigen::Vector3d& toward, int joint) {
  const Eigen::Vector3d across = toward - toward.dot(bone) * bone;
  if (across.norm() < 0.1) {
    throw InputError("rig: the bone of joint '" + std::string(JointName(joint)) +
                     "' points along its own rotation direction; cannot derive its axes");
  }
  return bone.cross(across.normalized()).normalized();
}

Eigen::Vector3d BoneDirection(const HandMesh& mesh, int joint) {
  const Eigen::Vector3d bone = mesh.joints[JointChild(joint)] - mesh.joints[joint];
  if (bone.norm() < kMinBoneLengthMm) {
    throw InputError("rig: joints '" + std::string(JointName(joint)) + "' and '" +
                     std::string(JointName(JointChild(joint))) + "' coincide");
  }
  return bone.normalized();
}

}  // namespace

double HandLength(const HandMesh& mesh) {
  return (mesh.joints[kMiddleTip] - mesh.joints[kWrist]).norm();
}

HandRig BuildRig(HandMesh mesh, Side side) {
  for (const SkinInfluences& influences : mesh.skin) {
    for (int slot = 0; slot < 4; ++slot) {
      if (influences.joints[slot] < 0 || influences.joints[slot] >= kNumJoints) {
        throw InputError("rig: skin refers to joint " + std::to_string(influences.joints[slot]));
      }
    }
  }
  for (int joint = 0; joint < kNumJoints; ++joint) {
    if (!mesh.joints[joint].allFinite()) {
      throw InputError("rig: joint '" + std::string(JointName(joint)) + "' is not finite");
    }
  }
  for (const Eigen::Vector3f& vertex : mesh.vertices) {
    if (!vertex.allFinite()) throw InputError("rig: a vertex is not finite");
  }
  if (mesh.skin.size() != mesh.vertices.size()) {
    throw InputError("rig: " + std::to_string(mesh.vertices.size()) + " vertices but " +
                     std::to_string(mesh.skin.size()) + " skin entries");
  }

  // Hand frame from the palm: up = wrist to middle MCP, across = pinky MCP to index
  // MCP (toward the thumb side for either hand).
  const Eigen::Vector3d wrist = mesh.joints[kWrist];
  const Eigen::Vector3d up = mesh.joints[kMiddleMcp] - wrist;
  const Eigen::Vector3d across = mesh.joints[kIndexMcp] - mesh.joints[kPinkyMcp];
  if (up.norm() < kMinBoneLengthMm || across.norm() < kMinBoneLengthMm ||
      up.normalized().cross(across.normalized()).norm() < 0.1) {
    throw InputError("rig: the wrist, index, middle and pinky MCP joints do not span a palm");
  }
  // The palm faces across x up for a right hand and the opposite way for a left one
  // (the left hand is the mirror image).
  const double mirror = side == Side::kRight ? 1.0 : -1.0;
  const Eigen::Vector3d palm_facing = (mirror * across.cross(up)).normalized();
  const Eigen::Vector3d y_axis = -up.normalized();
  const Eigen::Vector3d z_axis = OrthogonalTo(-palm_facing, y_axis);
  const Eigen::Vector3d x_axis = y_axis.cross(z_axis);

  HandRig rig;
  rig.side = side;
  Eigen::Matrix3d hand_from_input_rotation;
  hand_from_input_rotation << x_axis.transpose(), y_axis.transpose(), z_axis.transpose();
  rig.hand_from_input = Eigen::Isometry3d::Identity();
  rig.hand_from_input.linear() = hand_from_input_rotation;
  rig.hand_from_input.translation() = -(hand_from_input_rotation * wrist);

  for (auto& joint : mesh.joints) joint = rig.hand_from_input * joint;
  const Eigen::Matrix3f rotation = hand_from_input_rotation.cast<float>();
  const Eigen::Vector3f translation = rig.hand_from_input.translation().cast<float>();
  for (auto& vertex : mesh.vertices) vertex = rotation * vertex + translation;

  // In the hand frame the palm faces -z and the thumb side is +x (right) or -x (left).
  const Eigen::Vector3d toward_palm = -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d toward_thumb = mirror * Eigen::Vector3d::UnitX();
  for (int joint = 0; joint < kNumJoints; ++joint) {
    rig.flexion_axis[joint].setZero();
    rig.abduction_axis[joint].setZero();
    const int finger = JointFinger(joint);
    if (finger < 0 || IsTipJoint(joint)) continue;
    const Eigen::Vector3d bone = BoneDirection(mesh, joint);
    const int chain = JointChainIndex(joint);
    if (finger != kThumb) {
      rig.flexion_axis[joint] = AxisTurning(bone, toward_palm, joint);
      if (chain == 0) rig.abduction_axis[joint] = AxisTurning(bone, toward_thumb, joint);
      continue;
    }
    // Thumb: CMC flexion swings it across the palm (in the palm plane, toward the
    // pinky); CMC abduction lifts it out of the palm plane toward where the palm faces.
    // The thumb's nail faces sideways, so MCP and IP flex between the two.
    const Eigen::Vector3d across_palm = OrthogonalTo(-toward_thumb, toward_palm);
    if (chain == 0) {
      rig.flexion_axis[joint] = AxisTurning(bone, across_palm, joint);
      rig.abduction_axis[joint] = AxisTurning(bone, toward_palm, joint);
    } else {
      rig.flexion_axis[joint] = AxisTurning(bone, (toward_palm + across_palm).normalized(), joint);
    }
  }
  rig.labels = VertexPartLabels(mesh);
  rig.mesh = std::move(mesh);
  return rig;
}

}  // namespace handloop::sim

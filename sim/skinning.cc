#include "sim/skinning.h"

namespace handloop::sim {

PosedSkeleton PoseSkeleton(const HandRig& rig, const HandPose& pose,
                           const Eigen::Isometry3d& frame_from_pose) {
  // Each joint's frame has the identity rotation at rest (bind pose in the hand frame),
  // so a joint's posed frame is its parent's, moved to the joint and rotated by the
  // joint's angles about its rest axes: abduction about the parent-fixed axis, then
  // flexion about the axis carried along by the abduction.
  std::array<Eigen::Isometry3d, kNumJoints> joint_frames;
  const Eigen::Isometry3d root = frame_from_pose * pose.GlobalTransform();
  for (int joint = 0; joint < kNumJoints; ++joint) {
    const int parent = JointParent(joint);
    const Eigen::Vector3d& rest = rig.mesh.joints[joint];
    Eigen::Isometry3d frame =
        parent < 0 ? root * Eigen::Translation3d(rest)
                   : joint_frames[parent] * Eigen::Translation3d(rest - rig.mesh.joints[parent]);
    const int abduction = AbductionDof(joint);
    if (abduction >= 0) {
      frame.rotate(Eigen::AngleAxisd(pose.dofs[abduction], rig.abduction_axis[joint]));
    }
    const int flexion = FlexionDof(joint);
    if (flexion >= 0) {
      frame.rotate(Eigen::AngleAxisd(pose.dofs[flexion], rig.flexion_axis[joint]));
    }
    joint_frames[joint] = frame;
  }
  PosedSkeleton skeleton;
  for (int joint = 0; joint < kNumJoints; ++joint) {
    skeleton.joint_positions[joint] = joint_frames[joint].translation();
    skeleton.skinning[joint] = joint_frames[joint] * Eigen::Translation3d(-rig.mesh.joints[joint]);
  }
  return skeleton;
}

void SkinVertices(const HandRig& rig, const PosedSkeleton& skeleton, float* out_xyz) {
  std::array<Eigen::Matrix<float, 3, 4>, kNumJoints> transforms;
  for (int joint = 0; joint < kNumJoints; ++joint) {
    transforms[joint] = skeleton.skinning[joint].matrix().topRows<3>().cast<float>();
  }
  const auto& vertices = rig.mesh.vertices;
  const auto& skin = rig.mesh.skin;
  for (size_t i = 0; i < vertices.size(); ++i) {
    const SkinInfluences& influences = skin[i];
    Eigen::Matrix<float, 3, 4> blended = influences.weights[0] * transforms[influences.joints[0]];
    for (int slot = 1; slot < 4 && influences.weights[slot] > 0.f; ++slot) {
      blended += influences.weights[slot] * transforms[influences.joints[slot]];
    }
    const Eigen::Vector3f skinned = blended.leftCols<3>() * vertices[i] + blended.col(3);
    out_xyz[3 * i + 0] = skinned.x();
    out_xyz[3 * i + 1] = skinned.y();
    out_xyz[3 * i + 2] = skinned.z();
  }
}

std::array<Eigen::Vector3d, kNumKeypoints> Keypoints(const PosedSkeleton& skeleton) {
  std::array<Eigen::Vector3d, kNumKeypoints> keypoints;
  for (int k = 0; k < kNumKeypoints; ++k) keypoints[k] = skeleton.joint_positions[k + 1];
  return keypoints;
}

}  // namespace handloop::sim

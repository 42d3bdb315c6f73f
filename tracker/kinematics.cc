#include "tracker/kinematics.h"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace handloop::tracker {
namespace {

constexpr double kMinBoneLengthMm = 1.0;
constexpr int kNumGlobalDofs = 6;

void CheckJoint(int joint, const char* function) {
  if (joint < 0 || joint >= kNumJoints) {
    throw std::out_of_range(std::string(function) + ": no joint " + std::to_string(joint));
  }
}

constexpr int ChainIndexOf(int joint) {
  return joint >= kFirstFingerJoint ? (joint - kFirstFingerJoint) % kJointsPerFinger : -1;
}

constexpr int ParentOf(int joint) {
  if (joint == kForearmJoint) return -1;
  if (joint == kWristJoint) return kForearmJoint;
  return ChainIndexOf(joint) == 0 ? kWristJoint : joint - 1;
}

// The joint each DOF acts at (-1 for global DOFs), in pose.h's DOF order: the thumb's
// CMC flex, CMC abd, MCP flex, IP flex, then per finger MCP flex, MCP abd, PIP flex,
// DIP flex.
constexpr std::array<int, kNumDofs> MakeDofJoints() {
  std::array<int, kNumDofs> joints{};
  for (int dof = 0; dof < kNumGlobalDofs; ++dof) joints[dof] = -1;
  const int thumb_cmc = kFirstFingerJoint;
  joints[kThumbCmcFlex] = thumb_cmc;
  joints[kThumbCmcAbd] = thumb_cmc;
  joints[kThumbMcpFlex] = thumb_cmc + 1;
  joints[kThumbIpFlex] = thumb_cmc + 2;
  for (int finger = 1; finger < kNumFingers; ++finger) {
    const int mcp = kFirstFingerJoint + kJointsPerFinger * finger;
    const int first_dof = kIndexMcpFlex + 4 * (finger - 1);
    joints[first_dof + 0] = mcp;
    joints[first_dof + 1] = mcp;
    joints[first_dof + 2] = mcp + 1;
    joints[first_dof + 3] = mcp + 2;
  }
  return joints;
}
constexpr std::array<int, kNumDofs> kDofJoints = MakeDofJoints();

constexpr bool IsAbduction(int dof) {
  return dof == kThumbCmcAbd || dof == kIndexMcpAbd || dof == kMiddleMcpAbd || dof == kRingMcpAbd ||
         dof == kPinkyMcpAbd;
}

constexpr std::array<int, kNumJoints> MakeJointDofs(bool abduction) {
  std::array<int, kNumJoints> dofs{};
  for (int joint = 0; joint < kNumJoints; ++joint) dofs[joint] = -1;
  for (int dof = kNumGlobalDofs; dof < kNumDofs; ++dof) {
    if (IsAbduction(dof) == abduction) dofs[kDofJoints[dof]] = dof;
  }
  return dofs;
}
constexpr std::array<int, kNumJoints> kFlexionDofs = MakeJointDofs(false);
constexpr std::array<int, kNumJoints> kAbductionDofs = MakeJointDofs(true);

// Bit j of kMovedJoints[dof] is set if the DOF moves joint j: a table, since
// PointJacobian asks this for every DOF of every Gaussian in the optimizer's loop.
constexpr std::array<std::uint32_t, kNumDofs> MakeMovedJoints() {
  std::array<std::uint32_t, kNumDofs> moved{};
  for (int dof = 0; dof < kNumDofs; ++dof) {
    for (int joint = 0; joint < kNumJoints; ++joint) {
      bool moves = dof < kNumGlobalDofs;
      for (int ancestor = joint; ancestor >= 0 && !moves; ancestor = ParentOf(ancestor)) {
        moves = ancestor == kDofJoints[dof];
      }
      if (moves) moved[dof] |= std::uint32_t{1} << joint;
    }
  }
  return moved;
}
constexpr std::array<std::uint32_t, kNumDofs> kMovedJoints = MakeMovedJoints();

// Rotation axis that turns a bone pointing along `bone` toward `toward` for a positive
// angle (the simulator's rule, sim/hand_rig.cc): with a = bone x toward' (toward' the
// part of toward orthogonal to the bone), a x bone = toward'.
Eigen::Vector3d AxisTurning(const Eigen::Vector3d& bone, const Eigen::Vector3d& toward, int joint) {
  const Eigen::Vector3d across = toward - toward.dot(bone) * bone;
  if (across.norm() < 0.1) {
    throw std::invalid_argument("MakeSkeleton: the bone of joint " + std::to_string(joint) +
                                " points along its own rotation direction");
  }
  return bone.cross(across.normalized()).normalized();
}

}  // namespace

int JointParent(int joint) {
  CheckJoint(joint, "JointParent");
  return ParentOf(joint);
}

int JointFinger(int joint) {
  CheckJoint(joint, "JointFinger");
  return joint >= kFirstFingerJoint ? (joint - kFirstFingerJoint) / kJointsPerFinger : -1;
}

int JointChainIndex(int joint) {
  CheckJoint(joint, "JointChainIndex");
  return ChainIndexOf(joint);
}

int FlexionDof(int joint) {
  CheckJoint(joint, "FlexionDof");
  return kFlexionDofs[joint];
}

int AbductionDof(int joint) {
  CheckJoint(joint, "AbductionDof");
  return kAbductionDofs[joint];
}

int DofJoint(int dof) {
  if (dof < 0 || dof >= kNumDofs)
    throw std::out_of_range("DofJoint: no DOF " + std::to_string(dof));
  return kDofJoints[dof];
}

Skeleton MakeSkeleton(Side side, const std::array<Eigen::Vector3d, kNumJoints>& rest_positions) {
  Skeleton skeleton;
  skeleton.side = side;
  skeleton.rest_positions = rest_positions;
  const double mirror = side == Side::kRight ? 1.0 : -1.0;
  const Eigen::Vector3d toward_palm = -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d toward_thumb = mirror * Eigen::Vector3d::UnitX();
  // Across the palm toward the pinky; the thumb's nail faces sideways, so its MCP and
  // IP flex between across and palm.
  const Eigen::Vector3d across_palm = -toward_thumb;
  const Eigen::Vector3d thumb_curl = (toward_palm + across_palm).normalized();
  for (int joint = 0; joint < kNumJoints; ++joint) {
    skeleton.flexion_axis[joint].setZero();
    skeleton.abduction_axis[joint].setZero();
    const int finger = JointFinger(joint);
    const int chain = ChainIndexOf(joint);
    if (finger < 0 || chain == kJointsPerFinger - 1) continue;
    const Eigen::Vector3d bone_vector = rest_positions[joint + 1] - rest_positions[joint];
    if (!bone_vector.allFinite() || bone_vector.norm() < kMinBoneLengthMm) {
      throw std::invalid_argument("MakeSkeleton: joints " + std::to_string(joint) + " and " +
                                  std::to_string(joint + 1) + " coincide");
    }
    const Eigen::Vector3d bone = bone_vector.normalized();
    if (finger != 0) {
      skeleton.flexion_axis[joint] = AxisTurning(bone, toward_palm, joint);
      if (chain == 0) skeleton.abduction_axis[joint] = AxisTurning(bone, toward_thumb, joint);
    } else if (chain == 0) {
      skeleton.flexion_axis[joint] = AxisTurning(bone, across_palm, joint);
      skeleton.abduction_axis[joint] = AxisTurning(bone, toward_palm, joint);
    } else {
      skeleton.flexion_axis[joint] = AxisTurning(bone, thumb_curl, joint);
    }
  }
  return skeleton;
}

std::array<Eigen::Vector3d, kNumKeypoints> PosedSkeleton::Keypoints() const {
  std::array<Eigen::Vector3d, kNumKeypoints> keypoints;
  for (int k = 0; k < kNumKeypoints; ++k) keypoints[k] = joint_frames[k + 1].translation();
  return keypoints;
}

PosedSkeleton ForwardKinematics(const Skeleton& skeleton, const Pose& pose) {
  PosedSkeleton posed;
  const Eigen::Vector3d translation(pose[kGlobalTx], pose[kGlobalTy], pose[kGlobalTz]);
  const Eigen::Matrix3d rz =
      Eigen::AngleAxisd(pose[kGlobalRz], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d rzy =
      rz * Eigen::AngleAxisd(pose[kGlobalRy], Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d rotation =
      rzy * Eigen::AngleAxisd(pose[kGlobalRx], Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (int dof = kGlobalTx; dof <= kGlobalTz; ++dof) {
    posed.dof_axis[dof] = Eigen::Vector3d::Unit(dof - kGlobalTx);
    posed.dof_origin[dof].setZero();
  }
  // R = Rz Ry Rx: each Euler angle turns about its axis as carried by the rotations
  // applied after it.
  posed.dof_axis[kGlobalRz] = Eigen::Vector3d::UnitZ();
  posed.dof_axis[kGlobalRy] = rz.col(1);
  posed.dof_axis[kGlobalRx] = rzy.col(0);
  for (int dof = kGlobalRx; dof <= kGlobalRz; ++dof) posed.dof_origin[dof] = translation;

  const auto& rest = skeleton.rest_positions;
  for (int joint = 0; joint < kNumJoints; ++joint) {
    const int parent = ParentOf(joint);
    Eigen::Isometry3d& frame = posed.joint_frames[joint];
    if (parent < 0) {
      frame.linear() = rotation;
      frame.translation() = translation + rotation * rest[joint];
    } else {
      const Eigen::Isometry3d& parent_frame = posed.joint_frames[parent];
      frame.linear() = parent_frame.linear();
      frame.translation() = parent_frame * (rest[joint] - rest[parent]);
    }
    frame.makeAffine();
    const int abduction = kAbductionDofs[joint];
    if (abduction >= 0) {
      posed.dof_axis[abduction] = frame.linear() * skeleton.abduction_axis[joint];
      posed.dof_origin[abduction] = frame.translation();
      frame.linear() *=
          Eigen::AngleAxisd(pose[abduction], skeleton.abduction_axis[joint]).toRotationMatrix();
    }
    const int flexion = kFlexionDofs[joint];
    if (flexion >= 0) {
      posed.dof_axis[flexion] = frame.linear() * skeleton.flexion_axis[joint];
      posed.dof_origin[flexion] = frame.translation();
      frame.linear() *=
          Eigen::AngleAxisd(pose[flexion], skeleton.flexion_axis[joint]).toRotationMatrix();
    }
  }
  return posed;
}

bool DofMovesJoint(int dof, int joint) {
  if (dof < 0 || dof >= kNumDofs) {
    throw std::out_of_range("DofMovesJoint: no DOF " + std::to_string(dof));
  }
  CheckJoint(joint, "DofMovesJoint");
  return (kMovedJoints[dof] >> joint) & 1u;
}

Eigen::Matrix<double, 3, kNumDofs> PointJacobian(const PosedSkeleton& posed, int joint,
                                                 const Eigen::Vector3d& point) {
  CheckJoint(joint, "PointJacobian");
  Eigen::Matrix<double, 3, kNumDofs> jacobian;
  for (int dof = 0; dof < kNumDofs; ++dof) {
    if (!((kMovedJoints[dof] >> joint) & 1u)) {
      jacobian.col(dof).setZero();
    } else if (IsTranslation(dof)) {
      jacobian.col(dof) = posed.dof_axis[dof];
    } else {
      jacobian.col(dof) = posed.dof_axis[dof].cross(point - posed.dof_origin[dof]);
    }
  }
  return jacobian;
}

}  // namespace handloop::tracker

// The tracker's kinematic skeleton: 22 joints (forearm root, wrist, then the 20 finger
// joints and tips in keypoint order, as the simulator's), forward kinematics of the
// 26 DOFs (tracker/pose.h) and analytic Jacobians of points attached to bones.
//
// Conventions, shared with the simulator (DESIGN.md): the hand frame has the wrist
// at the origin, fingers along -y, the palm facing -z and the thumb on +x (right
// hand; a left hand mirrors x). Each joint's frame has the identity rotation at rest;
// a posed joint frame is its parent's, moved to the joint's rest offset and rotated
// by abduction about its rest abduction axis, then by flexion about its rest flexion
// axis carried along by the abduction. The hand frame sits in the camera frame at
// T(global_t) * Rz(rz) Ry(ry) Rx(rx).
#ifndef HANDLOOP_TRACKER_KINEMATICS_H_
#define HANDLOOP_TRACKER_KINEMATICS_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "tracker/pose.h"

namespace handloop::tracker {

inline constexpr int kNumJoints = 22;
// Joint k + 1 is keypoint k (0 wrist, 1-4 thumb CMC MCP IP tip, 5-8 index MCP PIP DIP
// tip, ... 17-20 pinky); joint 0 is the forearm root.
inline constexpr int kForearmJoint = 0;
inline constexpr int kWristJoint = 1;

// Parent joint of each joint (-1 for the forearm root).
int JointParent(int joint);

enum class Side { kRight, kLeft };

struct Skeleton {
  Side side = Side::kRight;
  std::array<Eigen::Vector3d, kNumJoints> rest_positions;  // hand frame, mm
  // Rest axes (hand frame, unit) of the joints that have the DOF; zero otherwise.
  std::array<Eigen::Vector3d, kNumJoints> flexion_axis;
  std::array<Eigen::Vector3d, kNumJoints> abduction_axis;
};

// The DOF turning a joint about its flexion or abduction axis, or -1.
int FlexionDof(int joint);
int AbductionDof(int joint);

// A posed skeleton, camera frame.
struct PosedSkeleton {
  std::array<Eigen::Isometry3d, kNumJoints> joint_frames;
  // For each DOF, what moves a point attached at or below it: revolute DOFs turn
  // about axis through origin (d point / d theta = axis x (point - origin));
  // translation DOFs move along axis (origin unused).
  std::array<Eigen::Vector3d, kNumDofs> dof_axis;
  std::array<Eigen::Vector3d, kNumDofs> dof_origin;
  std::array<Eigen::Vector3d, kNumKeypoints> Keypoints() const;
};

PosedSkeleton ForwardKinematics(const Skeleton& skeleton, const Pose& pose);

// Whether DOF `dof` moves points attached to joint `joint` (the DOF's joint is the
// joint or one of its ancestors; the 6 global DOFs move every joint).
bool DofMovesJoint(int dof, int joint);

// d point / d pose (3 x 26) of a point (camera frame) rigidly attached to joint
// `joint`'s frame. Columns of DOFs that do not move the joint are zero.
Eigen::Matrix<double, 3, kNumDofs> PointJacobian(const PosedSkeleton& posed, int joint,
                                                 const Eigen::Vector3d& point);

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_KINEMATICS_H_

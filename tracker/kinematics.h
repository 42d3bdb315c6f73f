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
// T(global_t) * Rz(rz) Ry(ry) Rx(rx); the forearm root's frame is that times its rest
// position.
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
// First joint of each finger (thumb CMC, then the index, middle, ring and pinky MCPs);
// a finger's joints are first .. first + 3, the last one its tip.
inline constexpr int kFirstFingerJoint = 2;
inline constexpr int kJointsPerFinger = 4;
inline constexpr int kNumFingers = 5;

// Parent joint of each joint (-1 for the forearm root). Throws std::out_of_range for
// a joint outside [0, kNumJoints).
int JointParent(int joint);

// Finger (0 thumb .. 4 pinky) of a finger joint, -1 for the forearm and the wrist.
int JointFinger(int joint);

// Position in its finger's chain: 0 CMC/MCP, 1 MCP/PIP, 2 IP/DIP, 3 tip; -1 for the
// forearm and the wrist.
int JointChainIndex(int joint);

enum class Side { kRight, kLeft };

struct Skeleton {
  Side side = Side::kRight;
  std::array<Eigen::Vector3d, kNumJoints> rest_positions;  // hand frame, mm
  // Rest axes (hand frame, unit) of the joints that have the DOF; zero otherwise. A
  // positive angle turns the joint's bone by the right-hand rule about the axis.
  std::array<Eigen::Vector3d, kNumJoints> flexion_axis;
  std::array<Eigen::Vector3d, kNumJoints> abduction_axis;
};

// A skeleton with the given rest joints (hand frame) and joint axes derived from the
// bone directions and the palm plane exactly as the simulator's rig derives them, so
// that a pose means the same on both sides: finger flexion turns the bone toward the
// palm (-z), finger MCP abduction toward the thumb side (+x right, -x left), thumb CMC
// flexion across the palm toward the pinky, thumb CMC abduction toward the palm, thumb
// MCP and IP flexion halfway between the two. Throws std::invalid_argument if a bone
// is shorter than 1 mm or points along the direction it should turn toward.
Skeleton MakeSkeleton(Side side, const std::array<Eigen::Vector3d, kNumJoints>& rest_positions);

// The DOF turning a joint about its flexion or abduction axis, or -1. Throws
// std::out_of_range for a joint outside [0, kNumJoints).
int FlexionDof(int joint);
int AbductionDof(int joint);

// The joint a joint-angle DOF acts at; -1 for the 6 global DOFs. Throws
// std::out_of_range for a DOF outside [0, kNumDofs).
int DofJoint(int dof);

// A posed skeleton, camera frame.
struct PosedSkeleton {
  std::array<Eigen::Isometry3d, kNumJoints> joint_frames;
  // For each DOF, what moves a point attached at or below it: revolute DOFs turn
  // about axis through origin (d point / d theta = axis x (point - origin));
  // translation DOFs move along axis (origin unused, zero). Global rotations turn
  // about the camera-frame axis of their Euler angle (rz: z, ry: Rz y, rx: Rz Ry x)
  // through the hand origin; joint DOFs about their current axis through the joint.
  std::array<Eigen::Vector3d, kNumDofs> dof_axis;
  std::array<Eigen::Vector3d, kNumDofs> dof_origin;
  std::array<Eigen::Vector3d, kNumKeypoints> Keypoints() const;
};

// Poses the skeleton. Angles are not clamped to their limits.
PosedSkeleton ForwardKinematics(const Skeleton& skeleton, const Pose& pose);

// Whether DOF `dof` moves points attached to joint `joint` (the DOF's joint is the
// joint or one of its ancestors; the 6 global DOFs move every joint). Throws
// std::out_of_range for an unknown DOF or joint.
bool DofMovesJoint(int dof, int joint);

// d point / d pose (3 x 26) of a point (camera frame) rigidly attached to joint
// `joint`'s frame: axis x (point - origin) for rotations, the axis for translations.
// Columns of DOFs that do not move the joint are zero. Throws std::out_of_range for an
// unknown joint.
Eigen::Matrix<double, 3, kNumDofs> PointJacobian(const PosedSkeleton& posed, int joint,
                                                 const Eigen::Vector3d& point);

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_KINEMATICS_H_

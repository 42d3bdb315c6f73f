// Forward kinematics of the rig and linear blend skinning.
#ifndef HANDLOOP_SIM_SKINNING_H_
#define HANDLOOP_SIM_SKINNING_H_

#include <Eigen/Geometry>
#include <array>

#include "sim/hand_pose.h"
#include "sim/hand_rig.h"

namespace handloop::sim {

struct PosedSkeleton {
  // Where each joint is, in the output frame (the pose's frame, moved by `frame_from_pose`).
  std::array<Eigen::Vector3d, kNumJoints> joint_positions;
  // Skinning transform of each joint: maps a bind-pose point (hand frame) rigidly
  // attached to joint j to the output frame.
  std::array<Eigen::Isometry3d, kNumJoints> skinning;
};

// Poses the skeleton. frame_from_pose changes the frame of the result, e.g. the camera
// from the world when the pose is given in the world; the identity otherwise.
PosedSkeleton PoseSkeleton(
    const HandRig& rig, const HandPose& pose,
    const Eigen::Isometry3d& frame_from_pose = Eigen::Isometry3d::Identity());

// Linear blend skinning of every vertex of rig.mesh into out_xyz (x y z per vertex,
// tightly packed floats, 3 * vertex count).
void SkinVertices(const HandRig& rig, const PosedSkeleton& skeleton, float* out_xyz);

// The 21 keypoints (keypoint k = joint k + 1) of a posed skeleton.
std::array<Eigen::Vector3d, kNumKeypoints> Keypoints(const PosedSkeleton& skeleton);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_SKINNING_H_

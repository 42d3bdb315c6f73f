// Test helpers: depth frames of the simulator's default hand for the tracker's tests,
// and the tracker-side view of the simulator's ground truth (for scoring only).
#ifndef HANDLOOP_TESTS_TRACKER_SIMULATED_FRAMES_H_
#define HANDLOOP_TESTS_TRACKER_SIMULATED_FRAMES_H_

#include <array>
#include <string>

#include "sim/hand_rig.h"
#include "sim/mesh_generator.h"
#include "sim/simulated_camera.h"
#include "tracker/pose.h"
#include "tracker/tracker_config.h"

namespace handloop::tracker {

inline const sim::HandRig& DefaultRig() {
  static const sim::HandRig rig =
      sim::BuildRig(sim::GenerateHandMesh(sim::HandShape(), sim::Side::kRight), sim::Side::kRight);
  return rig;
}

// A named pose at (0, y, z) mm, palm toward the camera, rotated by roll about the
// camera's axis.
inline sim::SceneState NamedPoseScene(const std::string& name, double y = 50.0, double z = 400.0,
                                      double roll = 0.0) {
  sim::SceneState scene;
  scene.hand_pose = *sim::FindNamedPose(name);
  scene.hand_pose.dofs[1] = y;
  scene.hand_pose.dofs[2] = z;
  scene.hand_pose.dofs[5] = roll;
  return scene;
}

// The same DOF conventions on both sides: a sim pose is a tracker pose.
inline Pose TrackerPose(const sim::HandPose& pose) {
  Pose result;
  for (int dof = 0; dof < kNumDofs; ++dof) result[dof] = pose.dofs[dof];
  return result;
}

// The depth-only tracker's config (2 particles): tests of it need no forest.
inline TrackerConfig DepthOnlyConfig() {
  TrackerConfig config;
  config.detection.mode = TrackerMode::kDepthOnly;
  config.particles.count = 2;
  return config;
}

inline double MeanFingertipError(const std::array<Eigen::Vector3d, kNumKeypoints>& estimate,
                                 const std::array<Eigen::Vector3d, sim::kNumKeypoints>& truth) {
  double sum = 0.0;
  for (int tip : {4, 8, 12, 16, 20}) sum += (estimate[tip] - truth[tip]).norm();
  return sum / 5.0;
}

}  // namespace handloop::tracker

#endif  // HANDLOOP_TESTS_TRACKER_SIMULATED_FRAMES_H_

// Test helpers: depth frames of the simulator's default hand for the tracker's tests,
// and the tracker-side view of the simulator's ground truth (for scoring only).
#ifndef HANDLOOP_TESTS_TRACKER_SIMULATED_FRAMES_H_
#define HANDLOOP_TESTS_TRACKER_SIMULATED_FRAMES_H_

#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "sim/hand_rig.h"
#include "sim/mesh_generator.h"
#include "sim/simulated_camera.h"
#include "tests/sim/test_hands.h"
#include "tracker/pose.h"
#include "tracker/tracker.h"
#include "tracker/tracker_config.h"

namespace handloop::tracker {

using sim::testing::DefaultRig;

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

struct FrameSequence {
  std::vector<cv::Mat> depth;
  std::vector<std::array<Eigen::Vector3d, sim::kNumKeypoints>> truth;
};

// frames frames of a motion from pose `from` to pose `to` (each DOF linearly),
// rendered through the senz3d model at 60 fps.
inline FrameSequence Interpolated(const sim::SceneState& from, const sim::SceneState& to,
                                  int frames, std::uint64_t seed = 5) {
  sim::SimulatedCamera camera(DefaultRig(), sim::CameraIntrinsics(),
                              sim::LoadSensorProfile("senz3d").parameters, seed);
  FrameSequence sequence;
  for (int i = 0; i < frames; ++i) {
    const double t = frames > 1 ? static_cast<double>(i) / (frames - 1) : 0.0;
    sim::SceneState scene = from;
    for (int dof = 0; dof < kNumDofs; ++dof) {
      scene.hand_pose.dofs[dof] = (1 - t) * from.hand_pose.dofs[dof] + t * to.hand_pose.dofs[dof];
    }
    sim::CapturedFrame frame;
    camera.Capture(scene, i, i / 60.0, &frame);
    sequence.depth.push_back(frame.sensor.depth.clone());
    sequence.truth.push_back(frame.truth.keypoints_camera);
  }
  return sequence;
}

inline double MeanFingertipError(const std::array<Eigen::Vector3d, kNumKeypoints>& estimate,
                                 const std::array<Eigen::Vector3d, sim::kNumKeypoints>& truth) {
  double sum = 0.0;
  for (int tip : {4, 8, 12, 16, 20}) sum += (estimate[tip] - truth[tip]).norm();
  return sum / 5.0;
}

// Every output of two runs' frames bitwise equal (the determinism tests: one thread
// against two), timings aside.
inline void ExpectSameResults(const std::vector<TrackResult>& a,
                              const std::vector<TrackResult>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].status, b[i].status) << i;
    for (int dof = 0; dof < kNumDofs; ++dof) EXPECT_EQ(a[i].pose[dof], b[i].pose[dof]) << i;
    EXPECT_EQ(a[i].energy, b[i].energy) << i;
    EXPECT_EQ(a[i].winning_particle, b[i].winning_particle) << i;
    EXPECT_EQ(a[i].guided_winner, b[i].guided_winner) << i;
    EXPECT_EQ(a[i].guided_pose, b[i].guided_pose) << i;
    EXPECT_EQ(a[i].counters.quads, b[i].counters.quads) << i;
    EXPECT_EQ(a[i].counters.labelled_pixels, b[i].counters.labelled_pixels) << i;
    EXPECT_EQ(a[i].counters.hand_quads, b[i].counters.hand_quads) << i;
    EXPECT_EQ(a[i].counters.gaussian_pairs, b[i].counters.gaussian_pairs) << i;
    EXPECT_EQ(a[i].counters.evaluations, b[i].counters.evaluations) << i;
    EXPECT_EQ(a[i].counters.iterations, b[i].counters.iterations) << i;
  }
}

}  // namespace handloop::tracker

#endif  // HANDLOOP_TESTS_TRACKER_SIMULATED_FRAMES_H_

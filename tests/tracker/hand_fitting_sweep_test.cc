// Experiment harness (disabled): tracking error on small and large simulated hands for
// fixed hand scales, and the fit's score over a grid of scales. Run with
//   tracker_test --gtest_also_run_disabled_tests --gtest_filter='HandFittingSweep*'
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "tests/sim/test_helpers.h"
#include "tests/tracker/simulated_frames.h"
#include "tracker/hand_fitting.h"
#include "tracker/tracker.h"

namespace handloop::tracker {
namespace {

using sim::testing::EnvironmentNumber;

struct Sequence {
  std::vector<cv::Mat> depth;
  std::vector<std::array<Eigen::Vector3d, sim::kNumKeypoints>> truth;
  std::vector<Pose> poses;
};

Sequence Render(const sim::HandShape& shape) {
  const sim::HandRig rig =
      sim::BuildRig(sim::GenerateHandMesh(shape, sim::Side::kRight), sim::Side::kRight);
  sim::SimulatedCamera camera(rig, sim::CameraIntrinsics(),
                              sim::LoadSensorProfile("senz3d").parameters, 3);
  Sequence s;
  const int frames = 20;
  for (int i = 0; i < frames; ++i) {
    const double t = i / double(frames - 1);
    sim::SceneState scene = NamedPoseScene("relaxed", 30 - 20 * t, 400 - 30 * t, 0.2 * t);
    if (EnvironmentNumber("OPEN", 0) > 0)
      scene = NamedPoseScene("open", 50, EnvironmentNumber("OPEN", 0));
    sim::CapturedFrame frame;
    camera.Capture(scene, i, i / 60.0, &frame);
    s.depth.push_back(frame.sensor.depth.clone());
    s.truth.push_back(frame.truth.keypoints_camera);
    s.poses.push_back(TrackerPose(scene.hand_pose));
  }
  return s;
}

double Track(const Sequence& s, TrackerConfig config, HandScales* fitted, double* fit_ms) {
  Tracker tracker(CameraIntrinsics(), config);
  double error = 0.0;
  const int skip = config.hand_fit.frames;
  for (size_t i = 0; i < s.depth.size(); ++i) {
    const TrackResult result = tracker.Track(s.depth[i], i / 60.0);
    if (result.timings.hand_fit_ms > 0) {
      if (fitted) *fitted = result.hand_scales;
      if (fit_ms) *fit_ms = result.timings.hand_fit_ms;
    }
    if (static_cast<int>(i) >= skip) error += MeanFingertipError(result.keypoints, s.truth[i]);
    if (EnvironmentNumber("DEBUG", 0) > 0) {
      std::printf("  frame %zu: %s E %.4f err %.2f\n", i,
                  std::string(TrackingStatusName(result.status)).c_str(), result.energy,
                  MeanFingertipError(result.keypoints, s.truth[i]));
      if (EnvironmentNumber("DEBUG", 0) > 1) {
        for (int dof = 0; dof < kNumDofs; ++dof) {
          const double d = result.pose[dof] - s.poses[i][dof];
          std::printf(" %.*s %.1f", static_cast<int>(GetDofInfo(dof).name.size()),
                      GetDofInfo(dof).name.data(), dof < 3 ? d : d * 180.0 / M_PI);
        }
        std::printf("\n");
      }
    }
  }
  return error / (s.depth.size() - skip);
}

sim::HandShape Shape(const std::string& name) {
  sim::HandShape shape;
  if (name == "small") {
    shape.length_mm = 160.0;
    shape.palm_width_mm = 74.0;
    shape.finger_thickness = EnvironmentNumber("THICK", 0.85);
  } else if (name == "large") {
    shape.length_mm = 205.0;
    shape.palm_width_mm = 95.0;
    shape.finger_thickness = EnvironmentNumber("THICK", 1.15);
  }
  return shape;
}

std::vector<double> List(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  std::stringstream in(value ? value : fallback);
  std::vector<double> out;
  for (std::string item; std::getline(in, item, ',');) out.push_back(std::atof(item.c_str()));
  return out;
}

// Tracking error for fixed scales (no fit).
TEST(HandFittingSweep, DISABLED_FixedScales) {
  for (const std::string hand : {"small", "large", "default"}) {
    if (std::getenv("HAND") && hand != std::getenv("HAND")) continue;
    const Sequence s = Render(Shape(hand));
    for (double l : List("L", "1")) {
      for (double w : List("W", "1")) {
        for (double g : List("S", "1")) {
          TrackerConfig config = DepthOnlyConfig();
          config.hand_scales = {l, w, g};
          std::printf("%s l %.3f w %.3f s %.3f: %.2f mm\n", hand.c_str(), l, w, g,
                      Track(s, config, nullptr, nullptr));
        }
      }
    }
    TrackerConfig config = DepthOnlyConfig();
    config.hand_fit.enabled = true;
    config.hand_fit.frames = static_cast<int>(EnvironmentNumber("FRAMES", config.hand_fit.frames));
    config.hand_fit.pose_iterations =
        static_cast<int>(EnvironmentNumber("FIT_ITER", config.hand_fit.pose_iterations));
    config.hand_fit.steps = static_cast<int>(EnvironmentNumber("FIT_STEPS", config.hand_fit.steps));
    config.hand_fit.rounds =
        static_cast<int>(EnvironmentNumber("FIT_ROUNDS", config.hand_fit.rounds));
    config.hand_fit.min_scale = EnvironmentNumber("FIT_MIN", config.hand_fit.min_scale);
    config.hand_fit.max_scale = EnvironmentNumber("FIT_MAX", config.hand_fit.max_scale);
    HandScales fitted;
    double ms = 0;
    const double error = Track(s, config, &fitted, &ms);
    std::printf("%s fit: l %.3f w %.3f s %.3f: %.2f mm (%.0f ms)\n", hand.c_str(), fitted.length,
                fitted.width, fitted.sigma, error, ms);
  }
}

}  // namespace
}  // namespace handloop::tracker

namespace handloop::tracker {
namespace {

// The fit's score along lines through the true scales, from the tracked poses (as the
// tracker fits) and from the true poses.
TEST(HandFittingSweep, DISABLED_ScoreLines) {
  for (const std::string hand : {"small", "large"}) {
    if (std::getenv("HAND") && hand != std::getenv("HAND")) continue;
    const sim::HandShape shape = Shape(hand);
    const Sequence s = Render(shape);
    const HandScales truth = {shape.length_mm / 185.0, shape.palm_width_mm / 85.0,
                              shape.palm_width_mm / 85.0 * shape.finger_thickness};
    TrackerConfig config = DepthOnlyConfig();
    const int n = static_cast<int>(EnvironmentNumber("FRAMES", 5));
    std::vector<HandFitFrame> tracked, true_frames;
    Tracker tracker(CameraIntrinsics(), config);
    for (int i = 0; i < n; ++i) {
      const TrackResult result = tracker.Track(s.depth[i], i / 60.0);
      const auto image = ComputeDepthGaussians(s.depth[i], config.depth).gaussians;
      tracked.push_back({image, result.pose, std::nullopt});
      true_frames.push_back({image, s.poses[i], std::nullopt});
    }
    HandFitConfig fit;
    fit.pose_iterations = static_cast<int>(EnvironmentNumber("ITER", fit.pose_iterations));
    std::vector<Energy> energies;
    std::vector<Pose> tracked_poses, true_poses;
    for (int i = 0; i < n; ++i) {
      energies.emplace_back(DefaultHandModel(), CameraIntrinsics(),
                            std::make_shared<DepthSimilarityFactor>(), config.weights, 12.0,
                            config.energy_options);
      energies.back().SetImage(tracked[i].image);
      tracked_poses.push_back(tracked[i].pose);
      true_poses.push_back(true_frames[i].pose);
    }
    for (int line = 0; line < 3; ++line) {
      for (double v = 0.7; v < 1.36; v += 0.05) {
        HandScales scales = truth;
        (line == 0 ? scales.length : line == 1 ? scales.width : scales.sigma) = v;
        const double a = ScoreHandScales(DefaultHandModel(), scales, CameraIntrinsics(), energies,
                                         tracked_poses, fit, config.optimizer)
                             .score;
        const double b = ScoreHandScales(DefaultHandModel(), scales, CameraIntrinsics(), energies,
                                         true_poses, fit, config.optimizer)
                             .score;
        std::printf("%s %s %.2f (truth %.3f): tracked %.4f true %.4f\n", hand.c_str(),
                    line == 0   ? "length"
                    : line == 1 ? "width"
                                : "sigma",
                    v,
                    line == 0   ? truth.length
                    : line == 1 ? truth.width
                                : truth.sigma,
                    a, b);
      }
    }
  }
}

}  // namespace
}  // namespace handloop::tracker

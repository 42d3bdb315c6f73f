// Per-user hand fitting on depth of simulated hands of other sizes: the fitted length
// scale must move toward the hand's, and the rest of the sequence must be tracked
// more accurately with the fitted model than with the default one (both measured
// here, on the same frames).
#include "tracker/hand_fitting.h"

#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <limits>
#include <memory>

#include "tests/tracker/simulated_frames.h"
#include "tracker/tracker.h"

namespace handloop::tracker {
namespace {

struct FitOutcome {
  HandScales scales;
  double error_default = 0.0;  // mean fingertip error over the frames after the fit
  double error_fitted = 0.0;
  double fit_ms = 0.0;
};

FitOutcome TrackWithAndWithoutFitting(const sim::HandShape& shape) {
  const sim::HandRig rig =
      sim::BuildRig(sim::GenerateHandMesh(shape, sim::Side::kRight), sim::Side::kRight);
  sim::SimulatedCamera camera(rig, sim::CameraIntrinsics(),
                              sim::LoadSensorProfile("senz3d").parameters, 3);
  std::vector<cv::Mat> depth;
  std::vector<std::array<Eigen::Vector3d, sim::kNumKeypoints>> truth;
  const int frames = 20;
  for (int i = 0; i < frames; ++i) {
    const double t = i / double(frames - 1);
    sim::SceneState scene = NamedPoseScene("relaxed", 30 - 20 * t, 400 - 30 * t, 0.2 * t);
    sim::CapturedFrame frame;
    camera.Capture(scene, i, i / 60.0, &frame);
    depth.push_back(frame.sensor.depth.clone());
    truth.push_back(frame.truth.keypoints_camera);
  }
  FitOutcome outcome;
  for (const bool fit : {false, true}) {
    TrackerConfig config = DepthOnlyConfig();
    config.hand_fit.enabled = fit;
    Tracker tracker(CameraIntrinsics(), config);
    double error = 0.0;
    for (int i = 0; i < frames; ++i) {
      const TrackResult result = tracker.Track(depth[i], i / 60.0);
      if (fit && result.timings.hand_fit_ms > 0) {
        outcome.fit_ms = result.timings.hand_fit_ms;
        outcome.scales = result.hand_scales;
      }
      if (i >= config.hand_fit.frames) error += MeanFingertipError(result.keypoints, truth[i]);
    }
    error /= frames - config.hand_fit.frames;
    (fit ? outcome.error_fitted : outcome.error_default) = error;
  }
  std::cout << "hand length " << shape.length_mm << " mm, width " << shape.palm_width_mm
            << " mm, thickness " << shape.finger_thickness << ": scales length "
            << outcome.scales.length << ", width " << outcome.scales.width << ", sigma "
            << outcome.scales.sigma << "; fingertip error " << outcome.error_default << " -> "
            << outcome.error_fitted << " mm; fit " << outcome.fit_ms << " ms\n";
  return outcome;
}

TEST(HandFittingTest, SmallHandGetsASmallerModel) {
  sim::HandShape shape;
  shape.length_mm = 160.0;
  shape.palm_width_mm = 74.0;
  shape.finger_thickness = 0.85;
  const FitOutcome outcome = TrackWithAndWithoutFitting(shape);
  EXPECT_LT(outcome.scales.length, 1.0);
  EXPECT_LT(outcome.scales.sigma, 1.0);
  EXPECT_LT(outcome.error_fitted, outcome.error_default);
}

TEST(HandFittingTest, LargeHandGetsALargerModel) {
  sim::HandShape shape;
  shape.length_mm = 205.0;
  shape.palm_width_mm = 95.0;
  shape.finger_thickness = 1.15;
  const FitOutcome outcome = TrackWithAndWithoutFitting(shape);
  EXPECT_GT(outcome.scales.length, 1.0);
  EXPECT_GT(outcome.scales.sigma, 1.0);
  EXPECT_LT(outcome.error_fitted, outcome.error_default);
}

// The fit's frame score is the normalized correlation of the image and the projected
// model: unchanged when every image Gaussian counts twice (the image's mass doubled),
// where equation 2's E_sim and a Dice-like score both change.
TEST(HandFittingTest, FrameScoreDoesNotDependOnTheImagesMass) {
  const sim::HandRig& rig = DefaultRig();
  sim::SimulatedCamera camera(rig, sim::CameraIntrinsics(),
                              sim::LoadSensorProfile("senz3d").parameters, 5);
  const sim::SceneState scene = NamedPoseScene("relaxed");
  sim::CapturedFrame frame;
  camera.Capture(scene, 0, 0.0, &frame);
  const std::vector<ImageGaussian> image =
      ComputeDepthGaussians(frame.sensor.depth, DepthGaussiansConfig()).gaussians;
  std::vector<ImageGaussian> doubled = image;
  doubled.insert(doubled.end(), image.begin(), image.end());
  const HandModel model = DefaultHandModel();
  const Pose pose = TrackerPose(scene.hand_pose);
  const auto energy_on = [&](const std::vector<ImageGaussian>& gaussians) {
    Energy energy(model, CameraIntrinsics(), std::make_shared<DepthSimilarityFactor>(),
                  EnergyWeights(), std::numeric_limits<double>::infinity());
    energy.SetImage(gaussians);
    return energy;
  };
  Energy single = energy_on(image);
  Energy twice = energy_on(doubled);
  EnergyParts parts_single, parts_twice;
  single.Evaluate(pose, nullptr, &parts_single);
  twice.Evaluate(pose, nullptr, &parts_twice);
  EXPECT_NEAR(parts_twice.similarity, 0.5 * parts_single.similarity, 1e-9);
  EXPECT_GT(parts_single.similarity, 0.1);
  EXPECT_NEAR(HandFitFrameScore(single, CameraIntrinsics(), pose),
              HandFitFrameScore(twice, CameraIntrinsics(), pose), 1e-9);
}

TEST(HandFittingTest, RefusesNoFramesAndABadRange) {
  const HandModel model = DefaultHandModel();
  HandFitConfig config;
  EXPECT_THROW(FitHandScales(model, CameraIntrinsics(), {}, config, PaperEnergy(), 12.0,
                             OptimizerConfig(), InitializationConfig()),
               std::invalid_argument);
  config.min_scale = 1.3;
  EXPECT_THROW(FitHandScales(model, CameraIntrinsics(), {HandFitFrame()}, config, PaperEnergy(),
                             12.0, OptimizerConfig(), InitializationConfig()),
               std::invalid_argument);
}

}  // namespace
}  // namespace handloop::tracker

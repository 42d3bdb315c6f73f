// The simulated camera: a hand rendered and measured, with the sensor's time effects
// (motion blur, frame drops, timestamp jitter) and the per-frame stress knobs.
#include "sim/simulated_camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/hand_rig.h"
#include "tests/sim/sensor_test_scenes.h"
#include "tests/sim/test_hands.h"

namespace handloop::sim {
namespace {

using testing::BitwiseEqual;
using testing::FrontalPlane;

using testing::BoxRig;

SceneState HandBeforeWall(double x_mm = 0.0) {
  SceneState scene;
  scene.hand_pose = *FindNamedPose("open");
  scene.hand_pose.dofs[0] = x_mm;
  scene.hand_pose.dofs[1] = 50.0;
  scene.hand_pose.dofs[2] = 400.0;
  scene.primitives = {FrontalPlane(650.0)};
  return scene;
}

TEST(SimulatedCameraTest, BitwiseIdenticalForAnyThreadCountAndRun) {
  const SensorParameters harsh = LoadSensorProfile("senz3d_harsh").parameters;
  const auto moving = [](double time) { return HandBeforeWall(200.0 * time); };
  CapturedFrame one, two, again;
  SimulatedCamera single(BoxRig(), CameraIntrinsics(), harsh, 77, 1);
  SimulatedCamera dual(BoxRig(), CameraIntrinsics(), harsh, 77, 2);
  SimulatedCamera repeat(BoxRig(), CameraIntrinsics(), harsh, 77, 1);
  int delivered = 0;
  for (std::uint32_t frame = 0; frame < 6; ++frame) {
    single.Capture(moving, frame, frame / 60.0, &one);
    dual.Capture(moving, frame, frame / 60.0, &two);
    repeat.Capture(moving, frame, frame / 60.0, &again);
    EXPECT_TRUE(BitwiseEqual(one.sensor, two.sensor)) << frame;
    EXPECT_TRUE(BitwiseEqual(one.sensor, again.sensor)) << frame;
    EXPECT_TRUE(BitwiseEqual(one.ideal.labels, two.ideal.labels)) << frame;
    delivered += one.sensor.delivered;
    EXPECT_GT(single.sensor().stats().edge_pixels, 0);
  }
  EXPECT_GT(delivered, 0);
}

TEST(SimulatedCameraTest, MotionBlurMixesTheEdgesOfAMovingHand) {
  // Supersampling off: every mixed depth then comes from the exposure's instants.
  SensorParameters parameters = LoadSensorProfile("senz3d").parameters;
  parameters.supersample = 1;
  parameters.depth_noise_mm_at_300mm = 0.0;
  parameters.amplitude_noise = 0.0;
  // 1 m/s sideways: 10 mm, several pixels, within a 10 ms exposure.
  const auto moving = [](double time) { return HandBeforeWall(1000.0 * time); };
  const auto count_mixed = [&](int samples) {
    parameters.exposure_ms = 10.0;
    parameters.exposure_samples = samples;
    SimulatedCamera camera(BoxRig(), CameraIntrinsics(), parameters, 3);
    CapturedFrame frame;
    camera.Capture(moving, 0, 0.0, &frame);
    int mixed = 0;
    const cv::Mat& depth = frame.sensor.depth;
    for (int y = 0; y < depth.rows; ++y) {
      for (int x = 0; x < depth.cols; ++x) {
        const int d = depth.at<std::uint16_t>(y, x);
        // Between the hand (about 385-415 mm) and the wall (650 mm).
        mixed += d > 430 && d < 630;
      }
    }
    return mixed;
  };
  EXPECT_EQ(count_mixed(1), 0);
  EXPECT_GT(count_mixed(4), 50);
}

TEST(SimulatedCameraTest, FrameDropsAndTimestampJitterFollowTheirParameters) {
  SensorParameters parameters;
  parameters.frame_drop_probability = 0.2;
  parameters.timestamp_jitter_ms = 2.0;
  CameraIntrinsics tiny;
  tiny.width = 8;
  tiny.height = 6;
  tiny.cx = 4;
  tiny.cy = 3;
  TimeOfFlightSensor sensor(tiny, parameters, 5);
  DepthRenderer renderer(tiny, {}, 0, {});
  renderer.SetPrimitives({FrontalPlane(400.0)});
  RenderedFrame ideal;
  renderer.Render(TimeOfFlightSensor::RequiredOutputs(), &ideal);
  constexpr int kFrames = 4000;
  int dropped = 0;
  double sum = 0.0, sum_squares = 0.0;
  for (int i = 0; i < kFrames; ++i) {
    SensorFrame frame;
    sensor.Measure(ideal, renderer, i, i / 60.0, &frame);
    dropped += !frame.delivered;
    EXPECT_EQ(frame.depth.empty(), !frame.delivered);
    const double error_ms = (frame.timestamp - i / 60.0) * 1e3;
    sum += error_ms;
    sum_squares += error_ms * error_ms;
  }
  const double p = parameters.frame_drop_probability;
  EXPECT_NEAR(dropped, p * kFrames, 5.0 * std::sqrt(kFrames * p * (1 - p)));
  EXPECT_NEAR(sum / kFrames, 0.0, 5.0 * 2.0 / std::sqrt(kFrames));
  EXPECT_NEAR(std::sqrt(sum_squares / kFrames), 2.0, 5.0 * 2.0 / std::sqrt(2.0 * kFrames));
}

TEST(SimulatedCameraTest, FixedPatternStaysAndBurstsComeAndGo) {
  SensorParameters parameters;
  parameters.fixed_pattern_mm = 3.0;
  parameters.invalid_burst_probability = 0.3;
  const testing::PrimitiveScene scene({FrontalPlane(400.0)});
  int bursts = 0;
  cv::Mat first_pattern;
  constexpr int kFrames = 40;
  for (std::uint32_t i = 0; i < kFrames; ++i) {
    const SensorFrame frame = scene.Measure(parameters, 8, i);
    const int burst_pixels = cv::countNonZero(frame.status == kPixelBurst);
    if (burst_pixels > 0) {
      ++bursts;
      // A disc of the configured radius, clipped by the image at most to a quarter.
      const double area =
          M_PI * parameters.invalid_burst_radius_px * parameters.invalid_burst_radius_px;
      EXPECT_GE(burst_pixels, 0.2 * area);
      EXPECT_LE(burst_pixels, 1.1 * area);
    }
    // The fixed pattern is the same in every frame, away from bursts.
    cv::Mat pattern;
    frame.depth.convertTo(pattern, CV_32F);
    pattern -= 400.0f;
    pattern.setTo(0, frame.status != kPixelValid);
    if (first_pattern.empty() && burst_pixels == 0) first_pattern = pattern;
    if (!first_pattern.empty() && burst_pixels == 0) {
      EXPECT_EQ(cv::countNonZero(pattern != first_pattern), 0) << i;
    }
  }
  EXPECT_NEAR(bursts, 0.3 * kFrames, 5.0 * std::sqrt(kFrames * 0.3 * 0.7));
  ASSERT_FALSE(first_pattern.empty());
  cv::Scalar mean, deviation;
  cv::meanStdDev(first_pattern, mean, deviation);
  // Offsets of sigma 3 mm, rounded to 1 mm.
  EXPECT_NEAR(deviation[0], std::sqrt(9.0 + 1.0 / 12.0), 0.1);
}

TEST(SimulatedCameraTest, EdgeJitterMovesOnlyEdgePixels) {
  SensorParameters parameters = LoadSensorProfile("ideal").parameters;
  parameters.edge_jitter_px = 0.5;
  SimulatedCamera camera(BoxRig(), CameraIntrinsics(), parameters, 4);
  const SceneState scene = HandBeforeWall();
  CapturedFrame a, b;
  camera.Capture(scene, 0, 0.0, &a);
  camera.Capture(scene, 1, 1 / 60.0, &b);
  const cv::Mat changed = a.sensor.depth != b.sensor.depth;
  EXPECT_GT(cv::countNonZero(changed), 20);
  // Every changed pixel is next to a depth edge of the ideal render.
  for (int y = 1; y + 1 < changed.rows; ++y) {
    for (int x = 1; x + 1 < changed.cols; ++x) {
      if (!changed.at<std::uint8_t>(y, x)) continue;
      bool near_edge = false;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          near_edge |= a.ideal.object_ids.at<std::uint8_t>(y, x) !=
                           a.ideal.object_ids.at<std::uint8_t>(y + dy, x + dx) ||
                       std::abs(a.ideal.depth_mm.at<float>(y, x) -
                                a.ideal.depth_mm.at<float>(y + dy, x + dx)) > 10.f;
        }
      }
      EXPECT_TRUE(near_edge) << x << "," << y;
    }
  }
}

}  // namespace
}  // namespace handloop::sim

// Statistical checks of the time-of-flight sensor model against its own parameters.
// Every tolerance comes from the sample size (k standard errors) or from a bound the
// model implies, never from a value tuned to pass.
#include "sim/tof_sensor.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <set>
#include <vector>

#include "sim/input_error.h"
#include "tests/sim/sensor_test_scenes.h"

namespace handloop::sim {
namespace {

using testing::FrontalPlane;
using testing::PlaneGeometry;
using testing::PrimitiveScene;

constexpr double kSigmas = 5.0;  // how many standard errors a statistic may stray

SensorParameters Senz3D() { return LoadSensorProfile("senz3d").parameters; }

// Depth noise on a frontal plane: per pixel sigma = noise / amplitude, plus the
// variance 1/12 of 1 mm rounding (Sheppard), over several frames.
void CheckPlaneNoise(double distance_mm) {
  const SensorParameters parameters = Senz3D();
  const PrimitiveScene scene({FrontalPlane(distance_mm)});
  const CameraIntrinsics intrinsics;
  const PlaneGeometry plane(intrinsics, scene.primitives()[0], parameters.albedo_background);
  double sum = 0.0, sum_standardized = 0.0;
  double centre_sum_squares = 0.0;
  int count = 0, centre_count = 0, dropped = 0;
  for (std::uint32_t frame = 0; frame < 4; ++frame) {
    const SensorFrame measured = scene.Measure(parameters, /*seed=*/42, frame);
    for (int y = 0; y < intrinsics.height; ++y) {
      for (int x = 0; x < intrinsics.width; ++x) {
        // Confidence dropouts (far corners at 600 mm) use their own draws: skipping
        // them biases nothing.
        if (measured.status.at<std::uint8_t>(y, x) != kPixelValid) {
          ++dropped;
          continue;
        }
        const double error = measured.depth.at<std::uint16_t>(y, x) - plane.Z(x, y);
        const double sigma = parameters.depth_noise_mm_at_300mm / plane.Amplitude(x, y);
        sum += error;
        sum_standardized += error * error / (sigma * sigma + 1.0 / 12.0);
        ++count;
        if (std::abs(x - intrinsics.cx) <= 10 && std::abs(y - intrinsics.cy) <= 10) {
          centre_sum_squares += error * error;
          ++centre_count;
        }
      }
    }
  }
  EXPECT_LT(dropped, count / 100) << distance_mm << " mm";
  // The criteria: sigma within 10% at the centre, mean within 0.2 mm.
  const double centre_sigma = parameters.depth_noise_mm_at_300mm / plane.Amplitude(160, 120);
  const double centre_measured = std::sqrt(centre_sum_squares / centre_count - 1.0 / 12.0);
  EXPECT_NEAR(centre_measured / centre_sigma, 1.0, 0.1) << distance_mm << " mm";
  EXPECT_NEAR(sum / count, 0.0, 0.2) << distance_mm << " mm";
  // Tighter, from the sample size: the standardized variance is 1 (0.99998 for the
  // 16-bit normal) within k * sqrt(2 / n).
  EXPECT_NEAR(sum_standardized / count, 1.0, kSigmas * std::sqrt(2.0 / count)) << distance_mm;
}

TEST(TimeOfFlightSensorTest, FrontalPlaneNoiseMatchesTheConfiguredSigma) {
  CheckPlaneNoise(300.0);
  CheckPlaneNoise(600.0);
}

TEST(TimeOfFlightSensorTest, DepthIsQuantized) {
  SensorParameters parameters = Senz3D();
  const PrimitiveScene scene({FrontalPlane(450.0)});
  std::set<int> values;
  const cv::Mat fine = scene.Measure(parameters, 1, 0).depth;
  for (auto it = fine.begin<std::uint16_t>(); it != fine.end<std::uint16_t>(); ++it) {
    values.insert(*it);
  }
  // 1 mm steps: noise of a few mm fills every millimetre around 450.
  for (int mm = 447; mm <= 453; ++mm) EXPECT_TRUE(values.count(mm)) << mm;
  parameters.quantization_mm = 4;
  const cv::Mat coarse = scene.Measure(parameters, 1, 0).depth;
  for (auto it = coarse.begin<std::uint16_t>(); it != coarse.end<std::uint16_t>(); ++it) {
    ASSERT_EQ(*it % 4, 0);
  }
}

TEST(TimeOfFlightSensorTest, TiltedPlaneDropsAsTheConfidenceModelPredicts) {
  SensorParameters parameters = Senz3D();
  parameters.supersample = 1;  // confidence alone; flying pixels are tested below
  const CameraIntrinsics intrinsics;
  for (const double tilt_degrees : {0.0, 80.0}) {
    const double tilt = tilt_degrees * M_PI / 180.0;
    Primitive plane = FrontalPlane(500.0);
    plane.normal = Eigen::Vector3d(0.0, std::sin(tilt), -std::cos(tilt));
    const PrimitiveScene scene({plane});
    const PlaneGeometry geometry(intrinsics, plane, parameters.albedo_background);
    double expected = 0.0, variance = 0.0;
    int dropped = 0, pixels = 0;
    for (std::uint32_t frame = 0; frame < 3; ++frame) {
      const SensorFrame measured = scene.Measure(parameters, 9, frame);
      for (int y = 0; y < intrinsics.height; ++y) {
        for (int x = 0; x < intrinsics.width; ++x) {
          const double z = geometry.Z(x, y);
          if (!(z > 250.0 && z < 800.0)) continue;  // clear of saturation and far limit
          const double p = 0.5 * std::erfc(-(parameters.min_amplitude - geometry.Amplitude(x, y)) /
                                           (parameters.amplitude_noise * std::sqrt(2.0)));
          expected += p;
          variance += p * (1.0 - p);
          dropped += measured.status.at<std::uint8_t>(y, x) == kPixelLowConfidence;
          ++pixels;
        }
      }
    }
    ASSERT_GT(pixels, 10000) << tilt_degrees;
    EXPECT_NEAR(dropped, expected, kSigmas * std::sqrt(variance) + 1.0) << tilt_degrees;
    if (tilt_degrees == 0.0) {
      EXPECT_EQ(dropped, 0);
    } else {
      EXPECT_GT(dropped, pixels / 10) << "a grazing plane loses many pixels";
    }
  }
}

TEST(TimeOfFlightSensorTest, SaturationAndFarLimitGiveTheirCodes) {
  SensorParameters parameters = Senz3D();
  const PrimitiveScene near({FrontalPlane(140.0)});
  SensorFrame frame = near.Measure(parameters, 3, 0);
  EXPECT_EQ(cv::countNonZero(frame.status != kPixelSaturated), 0);
  EXPECT_EQ(cv::countNonZero(frame.depth), 0);
  parameters.depthsense_codes = true;
  frame = near.Measure(parameters, 3, 0);
  EXPECT_EQ(cv::countNonZero(frame.depth != kDepthSenseSaturated), 0);

  // Beyond 1 m: out of range, code 32001 (or 0). Confidence and noise off, so the
  // far limit alone decides.
  parameters.min_amplitude = 0.0;
  parameters.amplitude_noise = 0.0;
  parameters.depth_noise_mm_at_300mm = 0.0;
  const PrimitiveScene far({FrontalPlane(1100.0)});
  frame = far.Measure(parameters, 3, 0);
  EXPECT_EQ(cv::countNonZero(frame.status != kPixelOutOfRange), 0);
  EXPECT_EQ(cv::countNonZero(frame.depth != kDepthSenseLowConfidence), 0);
  parameters.depthsense_codes = false;
  EXPECT_EQ(cv::countNonZero(far.Measure(parameters, 3, 0).depth), 0);
  // A plane inside the range is measured.
  const PrimitiveScene inside({FrontalPlane(800.0)});
  EXPECT_EQ(cv::countNonZero(inside.Measure(parameters, 3, 0).status != kPixelValid), 0);
}

TEST(TimeOfFlightSensorTest, SameSeedIsBitwiseIdenticalForAnyThreadCount) {
  const PrimitiveScene scene({FrontalPlane(650.0), testing::StepBox()}, /*threads=*/2);
  const SensorParameters parameters = LoadSensorProfile("senz3d_harsh").parameters;
  SensorParameters no_blur = parameters;
  no_blur.exposure_samples = 1;
  for (std::uint32_t frame = 0; frame < 3; ++frame) {
    const SensorFrame one = scene.Measure(no_blur, 5, frame, 1);
    const SensorFrame two = scene.Measure(no_blur, 5, frame, 2);
    const SensorFrame again = scene.Measure(no_blur, 5, frame, 1);
    if (!one.delivered) continue;
    EXPECT_TRUE(testing::BitwiseEqual(one, two)) << frame;
    EXPECT_TRUE(testing::BitwiseEqual(one, again)) << frame;
    EXPECT_FALSE(testing::BitwiseEqual(one, scene.Measure(no_blur, 6, frame, 1))) << frame;
  }
}

TEST(TimeOfFlightSensorTest, OtherSeedGivesOtherNoiseWithTheSameStatistics) {
  const SensorParameters parameters = Senz3D();
  const PrimitiveScene scene({FrontalPlane(400.0)});
  const PlaneGeometry plane(CameraIntrinsics(), scene.primitives()[0],
                            parameters.albedo_background);
  std::vector<double> variances;
  int differing = 0;
  const SensorFrame first = scene.Measure(parameters, 100, 0);
  for (const std::uint64_t seed : {100ull, 101ull}) {
    const SensorFrame frame = scene.Measure(parameters, seed, 0);
    double sum_squares = 0.0;
    for (int y = 0; y < frame.depth.rows; ++y) {
      for (int x = 0; x < frame.depth.cols; ++x) {
        const double error = frame.depth.at<std::uint16_t>(y, x) - plane.Z(x, y);
        const double sigma = parameters.depth_noise_mm_at_300mm / plane.Amplitude(x, y);
        sum_squares += error * error / (sigma * sigma + 1.0 / 12.0);
        differing += frame.depth.at<std::uint16_t>(y, x) != first.depth.at<std::uint16_t>(y, x);
      }
    }
    variances.push_back(sum_squares / frame.depth.total());
  }
  EXPECT_GT(differing, static_cast<int>(first.depth.total() / 2));
  // Two estimates of the same variance differ by at most k * sqrt(2 * 2 / n).
  EXPECT_NEAR(variances[0], variances[1], kSigmas * std::sqrt(4.0 / first.depth.total()));
}

TEST(TimeOfFlightSensorTest, RejectsRendersWithoutTheRequiredImages) {
  const PrimitiveScene scene({FrontalPlane(400.0)});
  TimeOfFlightSensor sensor(CameraIntrinsics(), Senz3D(), 1);
  RenderedFrame incomplete = scene.ideal();
  incomplete.cos_incidence.release();
  SensorFrame frame;
  EXPECT_THROW(sensor.Measure(incomplete, scene.renderer(), 0, 0.0, &frame), std::invalid_argument);
  SensorParameters bad = Senz3D();
  bad.supersample = 0;
  EXPECT_THROW(TimeOfFlightSensor(CameraIntrinsics(), bad, 1), InputError);
}

}  // namespace
}  // namespace handloop::sim

// Flying pixels of the time-of-flight sensor model at a step edge: a box whose front
// face is 200 mm before a wall. The test computes each pixel's footprint coverage
// and the phasor mixture it implies on its own, and bounds the share of flying
// pixels by the worst-case error of n x n stratified sampling.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <complex>
#include <iostream>
#include <vector>

#include "sim/tof_sensor.h"
#include "tests/sim/sensor_test_scenes.h"

namespace handloop::sim {
namespace {

using testing::FrontalPlane;
using testing::kStepBoxFrontMm;
using testing::PrimitiveScene;

constexpr double kWallMm = 700.0;

// The box's front face in pixel coordinates (a convex quadrilateral).
class FrontFace {
 public:
  explicit FrontFace(const CameraIntrinsics& intrinsics) {
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(testing::kStepBoxTurn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const double h = testing::kStepBoxHalfSideMm;
    const std::array<Eigen::Vector3d, 4> corners = {
        Eigen::Vector3d(-h, -h, 0), {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d point = turn * corners[i] + Eigen::Vector3d(0, 0, kStepBoxFrontMm);
      corners_[i] = intrinsics.Project(point);
    }
  }
  bool Inside(double x, double y) const {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d edge = corners_[(i + 1) % 4] - corners_[i];
      const Eigen::Vector2d to_point = Eigen::Vector2d(x, y) - corners_[i];
      if (edge.x() * to_point.y() - edge.y() * to_point.x() < 0.0) return false;
    }
    return true;
  }
  // Fraction of the unit square footprint of pixel (x, y) inside, by 64 x 64 samples.
  double Coverage(int x, int y) const {
    int inside = 0;
    for (int j = 0; j < 64; ++j) {
      for (int i = 0; i < 64; ++i)
        inside += Inside(x - 0.5 + (i + 0.5) / 64, y - 0.5 + (j + 0.5) / 64);
    }
    return inside / 4096.0;
  }
  double DistanceToBoundary(double x, double y) const {
    double nearest = 1e9;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d a = corners_[i], b = corners_[(i + 1) % 4], p(x, y);
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      nearest = std::min(nearest, (a + t * (b - a) - p).norm());
    }
    return nearest;
  }
  double DistanceToCorner(double x, double y) const {
    double nearest = 1e9;
    for (const Eigen::Vector2d& corner : corners_) {
      nearest = std::min(nearest, (corner - Eigen::Vector2d(x, y)).norm());
    }
    return nearest;
  }

 private:
  std::array<Eigen::Vector2d, 4> corners_;
};

// The mixed z of a footprint with coverage g of the box, per the DESIGN.md phasor
// model evaluated at the pixel centre.
double MixedDepth(const SensorParameters& parameters, const CameraIntrinsics& intrinsics, int x,
                  int y, double g) {
  const Eigen::Vector3d d = intrinsics.RayDirection(x, y);
  const double cosine = 1.0 / d.norm();  // both surfaces face the camera
  const double phase_per_mm = 4.0 * M_PI * parameters.modulation_mhz * 1e6 / 299792458.0e3;
  std::complex<double> sum = 0.0;
  for (const auto& [share, z, albedo] :
       {std::tuple{g, kStepBoxFrontMm, parameters.albedo_occluder},
        std::tuple{1.0 - g, kWallMm, parameters.albedo_background}}) {
    const double range = z * d.norm();
    sum += share * albedo * cosine * std::pow(300.0 / range, 2) *
           std::polar(1.0, phase_per_mm * range);
  }
  return std::arg(sum) / phase_per_mm / d.norm();
}

bool Flying(double depth) {
  return std::abs(depth - kStepBoxFrontMm) > 1.0 && std::abs(depth - kWallMm) > 1.0;
}

// The coverage whose mixed depth is `depth` (MixedDepth falls monotonically in g).
double CoverageOfDepth(const SensorParameters& parameters, const CameraIntrinsics& intrinsics,
                       int x, int y, double depth) {
  double low = 0.0, high = 1.0;
  for (int i = 0; i < 40; ++i) {
    const double middle = 0.5 * (low + high);
    (MixedDepth(parameters, intrinsics, x, y, middle) > depth ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

// The chance that pixel (x, y) comes out flying: with one uniformly placed sub-ray
// per cell, cell c sees the box with probability a_c (its area inside), so the
// number of sub-rays on the box is Poisson-binomial and sets the mixed depth.
double FlyingProbability(const SensorParameters& parameters, const CameraIntrinsics& intrinsics,
                         const FrontFace& face, int x, int y) {
  const int n = parameters.supersample;
  const double cell = parameters.footprint_px / n;
  std::vector<double> count_probability = {1.0};  // P(k sub-rays on the box)
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      int inside = 0;
      for (int b = 0; b < 16; ++b) {
        for (int a = 0; a < 16; ++a) {
          inside += face.Inside(x - 0.5 * parameters.footprint_px + (i + (a + 0.5) / 16) * cell,
                                y - 0.5 * parameters.footprint_px + (j + (b + 0.5) / 16) * cell);
        }
      }
      const double area = inside / 256.0;
      std::vector<double> next(count_probability.size() + 1, 0.0);
      for (size_t k = 0; k < count_probability.size(); ++k) {
        next[k] += count_probability[k] * (1.0 - area);
        next[k + 1] += count_probability[k] * area;
      }
      count_probability = next;
    }
  }
  double flying = 0.0;
  for (size_t k = 0; k < count_probability.size(); ++k) {
    const double g = static_cast<double>(k) / (n * n);
    flying += count_probability[k] * Flying(MixedDepth(parameters, intrinsics, x, y, g));
  }
  return flying;
}

struct EdgeCount {
  double expected = 0.0;  // expected flying count and its variance, from the model
  double variance = 0.0;
  int straddling = 0;               // pixels whose footprint crosses one edge of the face
  double sum_coverage_error = 0.0;  // sampled minus true coverage, summed
  int measured = 0;                 // straddling pixels with a valid depth
  int flying = 0;
  int surely = 0;    // flying for any sampling error within the worst-case bound
  int possibly = 0;  // flying for some sampling error within it
};

EdgeCount CountFlyingPixels(const SensorParameters& parameters) {
  const CameraIntrinsics intrinsics;
  const FrontFace face(intrinsics);
  const PrimitiveScene scene({FrontalPlane(kWallMm), testing::StepBox()});
  const SensorFrame frame = scene.Measure(parameters, 11, 0);
  const int n = parameters.supersample;
  const double margin = (2.0 * n - 1.0) / (n * n);  // cells a line can cut, over n^2
  EdgeCount count;
  for (int y = 0; y < intrinsics.height; ++y) {
    for (int x = 0; x < intrinsics.width; ++x) {
      const bool valid = frame.status.at<std::uint8_t>(y, x) == kPixelValid;
      const double depth = frame.depth.at<std::uint16_t>(y, x);
      if (valid && Flying(depth)) {
        EXPECT_LE(face.DistanceToBoundary(x, y), 1.0)
            << "flying pixel away from the edge at " << x << "," << y;
        EXPECT_GT(depth, kStepBoxFrontMm);
        EXPECT_LT(depth, kWallMm);
      }
      // A footprint wholly on one side is at least half a pixel from the boundary.
      const double coverage = face.DistanceToBoundary(x, y) > 0.75 ? (face.Inside(x, y) ? 1.0 : 0.0)
                                                                   : face.Coverage(x, y);
      if (coverage == 0.0 || coverage == 1.0 || face.DistanceToCorner(x, y) < 2.0) continue;
      ++count.straddling;
      count.flying += valid && Flying(depth);
      if (valid) {
        // The coverage the sensor's sub-rays saw is within the worst-case bound of the
        // true one (plus 1 mm of rounding, about 0.01 in coverage).
        const double sampled = CoverageOfDepth(parameters, intrinsics, x, y, depth);
        EXPECT_NEAR(sampled, coverage, margin + 0.02) << x << "," << y;
        count.sum_coverage_error += sampled - coverage;
        ++count.measured;
      }
      bool all = true, any = false;
      for (int k = 0; k <= 100; ++k) {
        const double g = std::clamp(coverage - margin + 2.0 * margin * k / 100.0, 0.0, 1.0);
        const bool flies = Flying(MixedDepth(parameters, intrinsics, x, y, g));
        all = all && flies;
        any = any || flies;
      }
      count.surely += all;
      count.possibly += any;
      const double p = FlyingProbability(parameters, intrinsics, face, x, y);
      count.expected += p;
      count.variance += p * (1.0 - p);
    }
  }
  return count;
}

SensorParameters NoiseFree(const std::string& profile) {
  SensorParameters parameters = LoadSensorProfile(profile).parameters;
  parameters.depth_noise_mm_at_300mm = 0.0;
  parameters.amplitude_noise = 0.0;
  return parameters;
}

TEST(FlyingPixelsTest, AppearAtTheEdgeBetweenTheSurfacesInTheExpectedShare) {
  for (const int n : {2, 3, 8}) {  // 2: the senz3d default
    SensorParameters parameters = NoiseFree("senz3d");
    parameters.supersample = n;
    const EdgeCount count = CountFlyingPixels(parameters);
    ASSERT_GT(count.straddling, 150) << n;
    EXPECT_GE(count.flying, count.surely) << n;
    EXPECT_LE(count.flying, count.possibly) << n;
    // The expected band: the model's expected count within 5 standard deviations, plus
    // 2 pixels for rounding at the 1 mm flying threshold.
    EXPECT_NEAR(count.flying, count.expected, 5.0 * std::sqrt(count.variance) + 2.0) << n;
    EXPECT_GT(count.flying, count.straddling / 4) << n;
    // Stratified sampling is unbiased: the mean coverage error is 0 within k standard
    // errors; a cell's indicator has variance <= 1/4 and a line cuts <= 2n - 1 cells.
    const double sigma = std::sqrt((2.0 * n - 1.0) / 4.0) / (n * n);
    EXPECT_NEAR(count.sum_coverage_error / count.measured, 0.0,
                5.0 * sigma / std::sqrt(count.measured) + 0.01)
        << n;
    if (n == 8) {
      EXPECT_GT(count.surely, count.straddling / 4) << "the n = 8 band is informative";
    }
    std::cout << "n = " << n << ": " << count.flying << " flying of " << count.straddling
              << " straddling pixels, worst-case band [" << count.surely << ", " << count.possibly
              << "], expected " << count.expected << " +- " << std::sqrt(count.variance) << "\n";
  }
}

TEST(FlyingPixelsTest, IdealSensorHasNone) {
  const EdgeCount count = CountFlyingPixels(LoadSensorProfile("ideal").parameters);
  EXPECT_GT(count.straddling, 150);
  EXPECT_EQ(count.flying, 0);
}

TEST(FlyingPixelsTest, NoisyFramesDeviateOnlyAtTheEdge) {
  const SensorParameters parameters = LoadSensorProfile("senz3d").parameters;
  const CameraIntrinsics intrinsics;
  const FrontFace face(intrinsics);
  const PrimitiveScene scene({FrontalPlane(kWallMm), testing::StepBox()});
  const SensorFrame frame = scene.Measure(parameters, 12, 0);
  for (int y = 0; y < intrinsics.height; ++y) {
    for (int x = 0; x < intrinsics.width; ++x) {
      if (frame.status.at<std::uint8_t>(y, x) != kPixelValid) continue;
      if (face.DistanceToBoundary(x, y) <= 1.0) continue;
      const bool on_box = face.Inside(x, y);
      const double z = on_box ? kStepBoxFrontMm : kWallMm;
      const Eigen::Vector3d d = intrinsics.RayDirection(x, y);
      const double albedo = on_box ? parameters.albedo_occluder : parameters.albedo_background;
      const double amplitude = albedo / d.norm() * std::pow(300.0 / (z * d.norm()), 2);
      const double sigma = parameters.depth_noise_mm_at_300mm / amplitude;
      // 6 sigma: about one pixel in 10^9 strays further by chance.
      ASSERT_NEAR(frame.depth.at<std::uint16_t>(y, x), z, 6.0 * sigma + 0.5) << x << "," << y;
    }
  }
}

}  // namespace
}  // namespace handloop::sim

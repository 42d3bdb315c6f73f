// Depth images and checks shared by the depth-Gaussian tests: synthetic scenes, the
// quadtree's contract, a plain reference of every step, and a rendered hand.
#ifndef HANDLOOP_TESTS_TRACKER_DEPTH_GAUSSIANS_TEST_SCENES_H_
#define HANDLOOP_TESTS_TRACKER_DEPTH_GAUSSIANS_TEST_SCENES_H_

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "sim/hand_pose.h"
#include "sim/hand_rig.h"
#include "sim/mesh_generator.h"
#include "sim/sensor_parameters.h"
#include "sim/simulated_camera.h"
#include "tracker/depth_gaussians.h"

namespace handloop::tracker {

inline cv::Mat Constant(int width, int height, int depth) {
  return cv::Mat(height, width, CV_16UC1, cv::Scalar(depth));
}

// A scene with steps, slopes, holes and out-of-volume patches; a pure function of
// its arguments (no random generator, so the image is the same everywhere).
inline cv::Mat Patchwork(int width, int height, int variant) {
  cv::Mat depth(height, width, CV_16UC1);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::uint32_t hash = (x * 73856093u) ^ (y * 19349663u) ^ (variant * 83492791u);
      int d = 300 + ((x / 11 + y / 7 + variant) % 5) * 30 + (x + 2 * y) % 9;  // steps, slopes
      if ((x / 23 + y / 19 + variant) % 4 == 0) d = 0;                        // holes
      if ((x / 31 + y / 13) % 7 == 3) d = 800;                                // background
      if (hash % 97 == 0) d = 32001 + hash % 2;                               // sensor codes
      if (hash % 89 == 0) d = 140;                                            // too near
      depth.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(d);
    }
  }
  return depth;
}

// Checks the quadtree's contract against the filtered depth it reports: leaves are
// aligned quads of allowed sizes that cover every valid pixel exactly once; a leaf
// larger than the minimum holds no invalid pixel and a depth range within epsilon;
// centre, sigma, valid count and mean depth follow from the quad's pixels.
inline void ExpectValidPartition(const DepthGaussians& result, const DepthGaussiansConfig& config) {
  const cv::Mat& filtered = result.filtered;
  cv::Mat covered(filtered.size(), CV_32SC1, cv::Scalar(0));
  for (const ImageGaussian& leaf : result.gaussians) {
    const int s = leaf.size;
    ASSERT_GE(s, config.min_quad_size);
    ASSERT_LE(s, config.max_quad_size);
    ASSERT_EQ(s & (s - 1), 0) << s;
    const double x0 = leaf.center.x() - 0.5 * (s - 1), y0 = leaf.center.y() - 0.5 * (s - 1);
    ASSERT_EQ(x0, std::floor(x0));
    ASSERT_EQ(y0, std::floor(y0));
    ASSERT_EQ(static_cast<int>(x0) % s, 0);
    ASSERT_EQ(static_cast<int>(y0) % s, 0);
    EXPECT_DOUBLE_EQ(leaf.sigma, s / std::sqrt(2.0));
    int valid = 0, invalid = 0, min = 65535, max = 0;
    double sum = 0;
    for (int y = static_cast<int>(y0); y < y0 + s; ++y) {
      for (int x = static_cast<int>(x0); x < x0 + s; ++x) {
        const bool inside = x < filtered.cols && y < filtered.rows;
        const int d = inside ? filtered.at<std::uint16_t>(y, x) : 0;
        if (d == 0) {
          ++invalid;
          continue;
        }
        ++covered.at<std::int32_t>(y, x);
        ++valid;
        sum += d;
        min = std::min(min, d);
        max = std::max(max, d);
      }
    }
    ASSERT_GT(valid, 0) << "a leaf without valid pixels at " << x0 << "," << y0;
    EXPECT_EQ(leaf.valid_pixels, valid);
    EXPECT_DOUBLE_EQ(leaf.depth, sum / valid);
    if (s > config.min_quad_size) {
      EXPECT_EQ(invalid, 0) << "invalid pixels in a " << s << " quad at " << x0 << "," << y0;
      EXPECT_LE(max - min, config.max_depth_range_mm) << s << " quad at " << x0 << "," << y0;
    }
  }
  for (int y = 0; y < filtered.rows; ++y) {
    for (int x = 0; x < filtered.cols; ++x) {
      const int expected = filtered.at<std::uint16_t>(y, x) != 0 ? 1 : 0;
      ASSERT_EQ(covered.at<std::int32_t>(y, x), expected) << "pixel " << x << "," << y;
    }
  }
  EXPECT_EQ(result.stats.leaves, static_cast<std::int64_t>(result.gaussians.size()));
  EXPECT_EQ(result.stats.pixels_used, cv::countNonZero(filtered));
}

inline bool BitwiseEqual(const DepthGaussians& a, const DepthGaussians& b) {
  if (a.gaussians.size() != b.gaussians.size()) return false;
  for (std::size_t i = 0; i < a.gaussians.size(); ++i) {
    const ImageGaussian &p = a.gaussians[i], &q = b.gaussians[i];
    const auto same = [](double u, double v) { return std::memcmp(&u, &v, sizeof u) == 0; };
    if (!same(p.center.x(), q.center.x()) || !same(p.center.y(), q.center.y()) ||
        !same(p.sigma, q.sigma) || !same(p.depth, q.depth) || p.size != q.size ||
        p.valid_pixels != q.valid_pixels || p.label != q.label) {
      return false;
    }
  }
  const cv::Mat x = a.filtered.clone(), y = b.filtered.clone();
  return x.size() == y.size() && x.type() == y.type() &&
         std::equal(x.datastart, x.dataend, y.datastart) &&
         a.stats.quads_visited == b.stats.quads_visited;
}

// The steps written plainly, to compare against: the volume, a median over the
// whole image re-masked, and a quadtree that rescans every quad's pixels.
inline cv::Mat ReferenceFiltered(const cv::Mat& depth, const DepthGaussiansConfig& config) {
  cv::Mat in_volume = depth.clone();
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      std::uint16_t& d = in_volume.at<std::uint16_t>(y, x);
      if (d < config.near_mm || d > config.far_mm) d = 0;
    }
  }
  if (config.median_kernel == 1) return in_volume;
  cv::Mat median;
  cv::medianBlur(in_volume, median, config.median_kernel);
  median.setTo(0, in_volume == 0);
  return median;
}

inline void ReferenceQuad(const cv::Mat& filtered, const DepthGaussiansConfig& config, int x0,
                          int y0, int size, std::vector<ImageGaussian>* leaves) {
  int valid = 0, min = 65535, max = 0;
  double sum = 0;
  for (int y = y0; y < y0 + size; ++y) {
    for (int x = x0; x < x0 + size; ++x) {
      const int d = x < filtered.cols && y < filtered.rows ? filtered.at<std::uint16_t>(y, x) : 0;
      if (d == 0) continue;
      ++valid;
      sum += d;
      min = std::min(min, d);
      max = std::max(max, d);
    }
  }
  if (valid == 0) return;
  if (size == config.min_quad_size ||
      (valid == size * size && max - min <= config.max_depth_range_mm)) {
    ImageGaussian leaf;
    leaf.center = Eigen::Vector2d(x0 + 0.5 * (size - 1), y0 + 0.5 * (size - 1));
    leaf.sigma = size / std::sqrt(2.0);
    leaf.depth = sum / valid;
    leaf.size = size;
    leaf.valid_pixels = valid;
    leaves->push_back(leaf);
    return;
  }
  const int half = size / 2;
  ReferenceQuad(filtered, config, x0, y0, half, leaves);
  ReferenceQuad(filtered, config, x0 + half, y0, half, leaves);
  ReferenceQuad(filtered, config, x0, y0 + half, half, leaves);
  ReferenceQuad(filtered, config, x0 + half, y0 + half, half, leaves);
}

inline DepthGaussians Reference(const cv::Mat& depth, const DepthGaussiansConfig& config) {
  DepthGaussians result;
  result.filtered = ReferenceFiltered(depth, config);
  const int root = config.max_quad_size;
  for (int y = 0; y < depth.rows; y += root) {
    for (int x = 0; x < depth.cols; x += root) {
      ReferenceQuad(result.filtered, config, x, y, root, &result.gaussians);
    }
  }
  return result;
}

// Leaves equal up to rounding of the mean (the reference sums in double).
inline void ExpectSameAsReference(const DepthGaussians& result, const cv::Mat& depth,
                                  const DepthGaussiansConfig& config) {
  const DepthGaussians expected = Reference(depth, config);
  EXPECT_EQ(cv::countNonZero(result.filtered != expected.filtered), 0) << "filtered differs";
  ASSERT_EQ(result.gaussians.size(), expected.gaussians.size());
  for (std::size_t i = 0; i < expected.gaussians.size(); ++i) {
    const ImageGaussian &got = result.gaussians[i], &want = expected.gaussians[i];
    ASSERT_EQ(got.center, want.center) << i;
    ASSERT_EQ(got.size, want.size) << i;
    ASSERT_EQ(got.sigma, want.sigma) << i;
    ASSERT_EQ(got.valid_pixels, want.valid_pixels) << i;
    ASSERT_NEAR(got.depth, want.depth, 1e-9) << i;
  }
}

// The default right hand, open, 400 mm in front of the camera and a wall at 700 mm
// (outside the working volume), measured with the senz3d profile.
inline const sim::CapturedFrame& RenderedHand() {
  static const sim::CapturedFrame frame = [] {
    const sim::HandRig rig = sim::BuildRig(
        sim::GenerateHandMesh(sim::HandShape(), sim::Side::kRight), sim::Side::kRight);
    sim::SimulatedCamera camera(rig, sim::CameraIntrinsics(),
                                sim::LoadSensorProfile("senz3d").parameters, /*seed=*/5);
    sim::SceneState scene;
    scene.hand_pose = *sim::FindNamedPose("open");
    scene.hand_pose.dofs[2] = 400.0;
    sim::Primitive wall;
    wall.type = sim::Primitive::Type::kPlane;
    wall.center = Eigen::Vector3d(0, 0, 700);
    wall.normal = -Eigen::Vector3d::UnitZ();
    wall.object_id = sim::kObjectBackground;
    scene.primitives = {wall};
    sim::CapturedFrame captured;
    camera.Capture(scene, 0, 0.0, &captured);
    return captured;
  }();
  return frame;
}

}  // namespace handloop::tracker

#endif  // HANDLOOP_TESTS_TRACKER_DEPTH_GAUSSIANS_TEST_SCENES_H_

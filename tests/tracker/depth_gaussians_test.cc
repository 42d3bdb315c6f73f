// The depth as a Gaussian mixture (paper section 3.1): the working volume, the median
// filter and the quadtree's partition, on synthetic images and on a rendered hand.
#include "tracker/depth_gaussians.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>

#include "tests/tracker/depth_gaussians_test_scenes.h"

namespace handloop::tracker {
namespace {

using ::testing::HasSubstr;

TEST(DepthGaussiansTest, AllZeroFrameGivesNoLeaves) {
  const DepthGaussians result = ComputeDepthGaussians(Constant(320, 240, 0), {});
  EXPECT_TRUE(result.gaussians.empty());
  EXPECT_EQ(result.stats.pixels_in_volume, 0);
  EXPECT_EQ(cv::countNonZero(result.filtered), 0);
}

TEST(DepthGaussiansTest, OutOfVolumeDepthsGiveNoLeaves) {
  cv::Mat depth(240, 320, CV_16UC1);
  const std::uint16_t outside[] = {1, 149, 601, 700, 32001, 32002, 65535};
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) depth.at<std::uint16_t>(y, x) = outside[(x + y) % 7];
  }
  const DepthGaussians result = ComputeDepthGaussians(depth, {});
  EXPECT_TRUE(result.gaussians.empty());
  EXPECT_EQ(result.stats.pixels_in_volume, 0);
}

TEST(DepthGaussiansTest, VolumeBoundsAreInclusive) {
  DepthGaussiansConfig config;
  config.median_kernel = 1;
  for (const int depth : {150, 600}) {
    const DepthGaussians result = ComputeDepthGaussians(Constant(16, 16, depth), config);
    ASSERT_EQ(result.gaussians.size(), 1u) << depth;
    EXPECT_EQ(result.gaussians[0].depth, depth);
  }
  config.near_mm = 150.5;  // fractional bounds: 150 is outside, 151 inside
  EXPECT_TRUE(ComputeDepthGaussians(Constant(16, 16, 150), config).gaussians.empty());
  EXPECT_EQ(ComputeDepthGaussians(Constant(16, 16, 151), config).gaussians.size(), 1u);
}

TEST(DepthGaussiansTest, ConstantDepthGivesMaxSizeQuadsOnly) {
  const DepthGaussiansConfig config;
  const DepthGaussians result = ComputeDepthGaussians(Constant(320, 240, 400), config);
  ASSERT_EQ(result.gaussians.size(), 20u * 15u);
  for (const ImageGaussian& leaf : result.gaussians) {
    EXPECT_EQ(leaf.size, 16);
    EXPECT_EQ(leaf.valid_pixels, 256);
    EXPECT_EQ(leaf.depth, 400.0);
  }
  // Root raster order, centres at x0 + 7.5.
  EXPECT_EQ(result.gaussians[0].center, Eigen::Vector2d(7.5, 7.5));
  EXPECT_EQ(result.gaussians[1].center, Eigen::Vector2d(23.5, 7.5));
  EXPECT_EQ(result.gaussians[20].center, Eigen::Vector2d(7.5, 23.5));
  EXPECT_EQ(result.stats.quads_visited, 300);
  ExpectValidPartition(result, config);
}

TEST(DepthGaussiansTest, EdgeRootsPastTheImageSplitAtTheBorder) {
  // 37 x 23: the last root column and row extend past the image.
  const DepthGaussiansConfig config;
  const DepthGaussians result = ComputeDepthGaussians(Constant(37, 23, 400), config);
  ExpectValidPartition(result, config);
  std::map<int, int> sizes;
  for (const ImageGaussian& leaf : result.gaussians) ++sizes[leaf.size];
  EXPECT_EQ(sizes[16], 2);  // the two whole roots; everything else at the border is smaller
  EXPECT_GT(sizes[1], 0);   // the odd last column and row
}

TEST(DepthGaussiansTest, LeavesPartitionEveryValidPixelForManyConfigs) {
  for (int variant = 0; variant < 3; ++variant) {
    const cv::Mat depth = Patchwork(173 + variant * 40, 131 + variant * 20, variant);
    for (const int max_size : {1, 4, 16, 32}) {
      for (const int min_size : {1, 2, 4}) {
        if (min_size > max_size) continue;
        for (const int kernel : {1, 3, 5}) {
          for (const double range : {0.0, 7.5, 20.0}) {
            DepthGaussiansConfig config;
            config.max_quad_size = max_size;
            config.min_quad_size = min_size;
            config.median_kernel = kernel;
            config.max_depth_range_mm = range;
            SCOPED_TRACE(::testing::Message()
                         << "variant " << variant << " max " << max_size << " min " << min_size
                         << " kernel " << kernel << " range " << range);
            const DepthGaussians result = ComputeDepthGaussians(depth, config);
            EXPECT_GT(result.gaussians.size(), 0u);
            ExpectValidPartition(result, config);
            ExpectSameAsReference(result, depth, config);
            if (HasFailure()) return;
          }
        }
      }
    }
  }
}

TEST(DepthGaussiansTest, MeanDepthOfAQuadWithinEpsilon) {
  // One 16 x 16 root, depths 400 .. 415 in a ramp: range 15 <= 20, so one leaf.
  cv::Mat depth(16, 16, CV_16UC1);
  double sum = 0;
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      depth.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(400 + (x + y) / 2);
      sum += 400 + (x + y) / 2;
    }
  }
  DepthGaussiansConfig config;
  config.median_kernel = 1;
  DepthGaussians result = ComputeDepthGaussians(depth, config);
  ASSERT_EQ(result.gaussians.size(), 1u);
  EXPECT_DOUBLE_EQ(result.gaussians[0].depth, sum / 256);
  EXPECT_EQ(result.gaussians[0].center, Eigen::Vector2d(7.5, 7.5));

  // Range 15 > 10: the root splits into four 8 x 8 quads of range 7, in Z order.
  config.max_depth_range_mm = 10.0;
  result = ComputeDepthGaussians(depth, config);
  ASSERT_EQ(result.gaussians.size(), 4u);
  const auto quad_mean = [&](int x0, int y0) {
    double quad_sum = 0;
    for (int y = y0; y < y0 + 8; ++y) {
      for (int x = x0; x < x0 + 8; ++x) quad_sum += depth.at<std::uint16_t>(y, x);
    }
    return quad_sum / 64;
  };
  const int corners[4][2] = {{0, 0}, {8, 0}, {0, 8}, {8, 8}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(result.gaussians[i].size, 8);
    EXPECT_EQ(result.gaussians[i].center,
              Eigen::Vector2d(corners[i][0] + 3.5, corners[i][1] + 3.5));
    EXPECT_DOUBLE_EQ(result.gaussians[i].depth, quad_mean(corners[i][0], corners[i][1]));
  }
  ExpectValidPartition(result, config);
}

TEST(DepthGaussiansTest, MinimumSizeLeavesAverageOnlyTheirValidPixels) {
  cv::Mat depth = Constant(4, 4, 0);
  depth.at<std::uint16_t>(0, 0) = 400;
  depth.at<std::uint16_t>(1, 1) = 430;  // range 30 > 20 and holes: split down to 2 x 2
  depth.at<std::uint16_t>(2, 3) = 500;
  DepthGaussiansConfig config;
  config.median_kernel = 1;
  config.max_quad_size = 4;
  config.min_quad_size = 2;
  const DepthGaussians result = ComputeDepthGaussians(depth, config);
  ASSERT_EQ(result.gaussians.size(), 2u);  // the two empty 2 x 2 quads are dropped
  EXPECT_EQ(result.gaussians[0].center, Eigen::Vector2d(0.5, 0.5));
  EXPECT_EQ(result.gaussians[0].valid_pixels, 2);
  EXPECT_EQ(result.gaussians[0].depth, 415.0);
  EXPECT_EQ(result.gaussians[1].center, Eigen::Vector2d(2.5, 2.5));
  EXPECT_EQ(result.gaussians[1].valid_pixels, 1);
  EXPECT_EQ(result.gaussians[1].depth, 500.0);
  ExpectValidPartition(result, config);
}

TEST(DepthGaussiansTest, MedianRemovesAnIsolatedFlyingPixel) {
  // A flying pixel alone between the hand and an out-of-volume background: dropped.
  cv::Mat depth = Constant(64, 64, 0);
  depth.at<std::uint16_t>(20, 20) = 520;
  DepthGaussians result = ComputeDepthGaussians(depth, {});
  EXPECT_TRUE(result.gaussians.empty());
  EXPECT_EQ(result.stats.median_removed, 1);
  DepthGaussiansConfig unfiltered;
  unfiltered.median_kernel = 1;
  EXPECT_EQ(ComputeDepthGaussians(depth, unfiltered).gaussians.size(), 1u);

  // A spike on a flat surface: replaced by the surface's depth, so the roots stay whole.
  depth = Constant(64, 64, 400);
  depth.at<std::uint16_t>(20, 20) = 520;
  result = ComputeDepthGaussians(depth, {});
  EXPECT_EQ(result.filtered.at<std::uint16_t>(20, 20), 400);
  EXPECT_EQ(result.gaussians.size(), 16u);
  EXPECT_GT(ComputeDepthGaussians(depth, unfiltered).gaussians.size(), 16u);
}

TEST(DepthGaussiansTest, MedianKeepsStraightSilhouettesAndInventsNoDepth) {
  // A 40 x 30 rectangle on nothing: the filter drops only its 4 corner pixels (5 of
  // their 9 neighbours are invalid) and fills no pixel around it.
  cv::Mat depth = Constant(96, 80, 0);
  depth(cv::Rect(13, 21, 40, 30)).setTo(400);
  const DepthGaussians result = ComputeDepthGaussians(depth, {});
  EXPECT_EQ(result.stats.pixels_in_volume, 1200);
  EXPECT_EQ(result.stats.median_removed, 4);
  EXPECT_EQ(result.filtered.at<std::uint16_t>(21, 13), 0);
  EXPECT_EQ(result.filtered.at<std::uint16_t>(21, 14), 400);
  EXPECT_EQ(result.filtered.at<std::uint16_t>(22, 13), 400);
  EXPECT_EQ(cv::countNonZero(result.filtered(cv::Rect(13, 21, 40, 30))), 1196);
  EXPECT_EQ(cv::countNonZero(result.filtered), 1196);
  ExpectValidPartition(result, {});
}

TEST(DepthGaussiansTest, MedianSnapsSilhouetteFlyingPixelsOntoTheNearSurface) {
  // A surface at 400 mm, a column of flying pixels at 520 mm, then nothing: the flying
  // pixels have 3 invalid neighbours, so their median is the 2nd nearest valid depth.
  cv::Mat depth = Constant(64, 32, 0);
  depth(cv::Rect(0, 0, 40, 32)).setTo(400);
  depth(cv::Rect(40, 0, 1, 32)).setTo(520);
  const DepthGaussians result = ComputeDepthGaussians(depth, {});
  for (int y = 1; y < 31; ++y) EXPECT_EQ(result.filtered.at<std::uint16_t>(y, 40), 400) << y;
  EXPECT_EQ(result.filtered.at<std::uint16_t>(16, 41), 0);
}

TEST(DepthGaussiansTest, SameAsReferenceOnTheRenderedHand) {
  const cv::Mat& depth = RenderedHand().sensor.depth;
  for (const int kernel : {1, 3, 5}) {
    for (const int min_size : {1, 2}) {
      DepthGaussiansConfig config;
      config.median_kernel = kernel;
      config.min_quad_size = min_size;
      SCOPED_TRACE(::testing::Message() << "kernel " << kernel << " min " << min_size);
      ExpectSameAsReference(ComputeDepthGaussians(depth, config), depth, config);
    }
  }
}

TEST(DepthGaussiansTest, BuilderReusedAcrossFramesMatchesTheFunction) {
  // Frames of different sizes and contents through one builder, into one result:
  // nothing of a previous frame may leak into the next.
  DepthGaussiansBuilder builder(DepthGaussiansConfig{});
  DepthGaussians reused;
  const cv::Mat frames[] = {RenderedHand().sensor.depth, Patchwork(173, 131, 0),
                            Constant(320, 240, 0),       Patchwork(320, 240, 1),
                            Constant(37, 23, 400),       RenderedHand().sensor.depth};
  for (const cv::Mat& frame : frames) {
    builder.Compute(frame, &reused);
    const DepthGaussians fresh = ComputeDepthGaussians(frame, builder.config());
    EXPECT_TRUE(BitwiseEqual(reused, fresh)) << frame.cols << "x" << frame.rows;
    EXPECT_EQ(reused.stats.pixels_in_volume, fresh.stats.pixels_in_volume);
    EXPECT_EQ(reused.stats.pixels_used, fresh.stats.pixels_used);
  }
  // The previous frame's filtered depth as the next input: read, not overwritten.
  for (const int kernel : {1, 3}) {
    DepthGaussiansConfig config;
    config.median_kernel = kernel;
    DepthGaussiansBuilder again(config);
    again.Compute(RenderedHand().sensor.depth, &reused);
    const cv::Mat input = reused.filtered;
    const DepthGaussians expected = ComputeDepthGaussians(input.clone(), config);
    again.Compute(input, &reused);
    EXPECT_TRUE(BitwiseEqual(reused, expected)) << kernel;
  }
  EXPECT_THROW(DepthGaussiansBuilder([] {
                 DepthGaussiansConfig config;
                 config.median_kernel = 2;
                 return config;
               }()),
               std::invalid_argument);
  EXPECT_THROW(builder.Compute(cv::Mat(), &reused), std::invalid_argument);
}

TEST(DepthGaussiansTest, StatsCountTheWork) {
  cv::Mat depth = Constant(64, 48, 0);
  depth(cv::Rect(8, 8, 20, 20)).setTo(400);
  depth.at<std::uint16_t>(40, 50) = 450;  // isolated: removed by the median
  depth.at<std::uint16_t>(2, 2) = 900;    // out of volume
  const DepthGaussians result = ComputeDepthGaussians(depth, {});
  EXPECT_EQ(result.stats.pixels_in_volume, 401);
  EXPECT_EQ(result.stats.median_removed, 5);  // the isolated pixel and the square's corners
  EXPECT_EQ(result.stats.pixels_used, 396);
  EXPECT_EQ(result.stats.leaves, static_cast<std::int64_t>(result.gaussians.size()));
  EXPECT_GE(result.stats.quads_visited, result.stats.leaves);
}

TEST(DepthGaussiansTest, AcceptsARegionOfALargerImage) {
  const cv::Mat big = Patchwork(300, 200, 1);
  const cv::Mat roi = big(cv::Rect(17, 9, 150, 120));
  ASSERT_FALSE(roi.isContinuous());
  EXPECT_TRUE(BitwiseEqual(ComputeDepthGaussians(roi, {}), ComputeDepthGaussians(roi.clone(), {})));
}

TEST(DepthGaussiansTest, BadInputThrows) {
  const auto message = [](const cv::Mat& depth, const DepthGaussiansConfig& config) {
    try {
      ComputeDepthGaussians(depth, config);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no exception");
  };
  const cv::Mat good = Constant(32, 32, 400);
  EXPECT_THAT(message(cv::Mat(), {}), HasSubstr("empty"));
  EXPECT_THAT(message(cv::Mat(32, 32, CV_8UC1, cv::Scalar(4)), {}), HasSubstr("CV_16UC1"));
  EXPECT_THAT(message(cv::Mat(32, 32, CV_32FC1, cv::Scalar(400)), {}), HasSubstr("got CV_32FC1"));
  EXPECT_THAT(message(cv::Mat(32, 32, CV_16UC3), {}), HasSubstr("CV_16UC1"));

  const auto with = [](auto edit) {
    DepthGaussiansConfig config;
    edit(config);
    return config;
  };
  EXPECT_THAT(message(good, with([](auto& c) { c.max_quad_size = 12; })),
              HasSubstr("max_quad_size must be a power of two"));
  EXPECT_THAT(message(good, with([](auto& c) { c.max_quad_size = 512; })),
              HasSubstr("max_quad_size"));
  EXPECT_THAT(message(good, with([](auto& c) { c.max_quad_size = 0; })),
              HasSubstr("max_quad_size"));
  EXPECT_THAT(message(good, with([](auto& c) { c.min_quad_size = 3; })),
              HasSubstr("min_quad_size"));
  EXPECT_THAT(message(good, with([](auto& c) { c.min_quad_size = 32; })),
              HasSubstr("min_quad_size"));
  EXPECT_THAT(message(good, with([](auto& c) { c.median_kernel = 4; })),
              HasSubstr("median_kernel"));
  EXPECT_THAT(message(good, with([](auto& c) { c.median_kernel = 7; })),
              HasSubstr("median_kernel"));
  EXPECT_THAT(message(good, with([](auto& c) { c.median_kernel = 0; })),
              HasSubstr("median_kernel"));
  EXPECT_THAT(message(good, with([](auto& c) { c.near_mm = 600; })),
              HasSubstr("far_mm (600) must be > near_mm (600)"));
  EXPECT_THAT(message(good, with([](auto& c) { c.near_mm = 700; })), HasSubstr("near_mm"));
  EXPECT_THAT(message(good, with([](auto& c) { c.near_mm = 0; })), HasSubstr("near_mm"));
  EXPECT_THAT(message(good, with([](auto& c) { c.near_mm = NAN; })), HasSubstr("near_mm"));
  EXPECT_THAT(message(good, with([](auto& c) { c.far_mm = 32001; })), HasSubstr("32001"));
  EXPECT_THAT(message(good, with([](auto& c) { c.max_depth_range_mm = -1; })),
              HasSubstr("max_depth_range_mm"));
  EXPECT_THAT(message(good, with([](auto& c) { c.max_depth_range_mm = INFINITY; })),
              HasSubstr("max_depth_range_mm"));
  EXPECT_THAT(message(good, {}), "no exception");
}

TEST(DepthGaussiansTest, RenderedHandGivesASensibleMixture) {
  const sim::CapturedFrame& frame = RenderedHand();
  const DepthGaussiansConfig config;
  const DepthGaussians result = ComputeDepthGaussians(frame.sensor.depth, config);
  ExpectValidPartition(result, config);
  EXPECT_GE(result.gaussians.size(), 100u);
  EXPECT_LE(result.gaussians.size(), 2000u);

  // The wall is outside the volume, so the leaves are the hand: they cover nearly
  // every pixel the ideal render labels hand, and nearly nothing else.
  const cv::Mat hand = frame.ideal.labels != 0;
  const int hand_pixels = cv::countNonZero(hand);
  const int used = cv::countNonZero(result.filtered);
  const int hand_used = cv::countNonZero((result.filtered != 0) & hand);
  ASSERT_GT(hand_pixels, 2000);
  EXPECT_GT(hand_used, 0.95 * hand_pixels);
  EXPECT_GT(hand_used, 0.98 * used);
  for (const ImageGaussian& leaf : result.gaussians) {
    EXPECT_GT(leaf.depth, 330.0);
    EXPECT_LT(leaf.depth, 470.0);
  }

  std::map<int, int> sizes;
  for (const ImageGaussian& leaf : result.gaussians) ++sizes[leaf.size];
  std::cout << "rendered hand: " << hand_pixels << " hand pixels, " << used << " used, "
            << result.gaussians.size() << " leaves (";
  for (const auto& [size, count] : sizes) std::cout << " " << size << ":" << count;
  std::cout << " ), " << result.stats.quads_visited << " quads visited, "
            << result.stats.median_removed << " removed by the median\n";
}

TEST(DepthGaussiansTest, DeterministicBitwise) {
  const cv::Mat& depth = RenderedHand().sensor.depth;
  const DepthGaussians first = ComputeDepthGaussians(depth, {});
  const DepthGaussians second = ComputeDepthGaussians(depth.clone(), {});
  EXPECT_TRUE(BitwiseEqual(first, second));
  const cv::Mat patchwork = Patchwork(320, 240, 2);
  EXPECT_TRUE(
      BitwiseEqual(ComputeDepthGaussians(patchwork, {}), ComputeDepthGaussians(patchwork, {})));
}

}  // namespace
}  // namespace handloop::tracker

#include "tracker/internal/forest_feature.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace handloop::tracker::internal {
namespace {

// A pixel at 400 mm with, 10 px to its right, a wall at 700 mm (outside the volume:
// background), 10 px below a wall at 520 mm, 10 px above a hole and 10 px to its left
// a surface in front of it at 380 mm.
cv::Mat Probes() {
  cv::Mat depth(40, 40, CV_16UC1, cv::Scalar(400));
  depth.at<std::uint16_t>(20, 30) = 700;
  depth.at<std::uint16_t>(30, 20) = 520;
  depth.at<std::uint16_t>(10, 20) = 0;
  depth.at<std::uint16_t>(20, 10) = 380;
  return depth;
}

// Offsets in pixel-mm: 10 px at 400 mm is 4000.
constexpr float kRight[2] = {4000, 0}, kBelow[2] = {0, 4000}, kAbove[2] = {0, -4000},
                kLeft[2] = {-4000, 0}, kHere[2] = {0, 0}, kOutside[2] = {40000, 0};

float Response(const DepthView& view, const float u[2], const float v[2]) {
  return view.Feature(20, 20, 400, 1.0f / 400, u, v);
}

TEST(ForestFeatureTest, ProbesReadDepthBackgroundAndHolesAsDocumented) {
  const cv::Mat depth = Probes();
  const DepthView view(depth, 150, 600, 10000, 10000);
  EXPECT_EQ(Response(view, kRight, kHere), 10000 - 400);  // outside the volume
  EXPECT_EQ(Response(view, kBelow, kHere), 120);
  EXPECT_EQ(Response(view, kAbove, kHere), 10000 - 400);  // a hole reads the hole value
  EXPECT_EQ(Response(view, kLeft, kBelow), 380 - 520);
  EXPECT_EQ(Response(view, kOutside, kHere), 10000 - 400);  // outside the image
  const DepthView holes_near(depth, 150, 600, 10000, 0);
  EXPECT_EQ(Response(holes_near, kAbove, kHere), -400);
}

TEST(ForestFeatureTest, TheFarClampCapsProbesBehindThePixel) {
  const cv::Mat depth = Probes();
  const DepthView view(depth, 150, 600, 10000, 10000, 100);
  // Background, the image's outside, a hole and the wall 120 mm behind all read 500 mm.
  EXPECT_EQ(Response(view, kRight, kHere), 100);
  EXPECT_EQ(Response(view, kOutside, kHere), 100);
  EXPECT_EQ(Response(view, kAbove, kHere), 100);
  EXPECT_EQ(Response(view, kBelow, kHere), 100);
  EXPECT_EQ(Response(view, kRight, kBelow), 0);
  // In front of the pixel and within the clamp nothing changes.
  EXPECT_EQ(Response(view, kLeft, kHere), -20);
  const DepthView wide(depth, 150, 600, 10000, 10000, 150);
  EXPECT_EQ(Response(wide, kBelow, kHere), 120);
  EXPECT_EQ(Response(wide, kLeft, kBelow), 380 - 520);
  // Both offset layouts (adjacent u, v take the SSE2 path) give the same responses.
  const float adjacent[4] = {4000, 0, 0, 4000};
  EXPECT_EQ(view.Feature(20, 20, 400, 1.0f / 400, adjacent, adjacent + 2), 0);
  EXPECT_EQ(wide.Feature(20, 20, 400, 1.0f / 400, adjacent, adjacent + 2), 150 - 120);
}

TEST(ForestFeatureTest, TheContextFeatureReadsTheFirstStagesLabelsAsIndicators) {
  // First-stage labels: 3 at the pixel (20, 20), 5 10 px right of it and 10 px below,
  // 0 elsewhere.
  cv::Mat labels(40, 40, CV_8UC1, cv::Scalar(0));
  labels.at<std::uint8_t>(20, 20) = 3;
  labels.at<std::uint8_t>(20, 30) = 5;
  labels.at<std::uint8_t>(30, 20) = 5;
  const LabelView view(labels);
  const auto feature = [&](const float u[2], const float v[2], int part) {
    return ContextFeature(20, 20, 1.0f / 400, u, v, part, view);
  };
  EXPECT_EQ(feature(kRight, kHere, 5), 1);   // [5 == 5] - [3 == 5]
  EXPECT_EQ(feature(kRight, kHere, 3), -1);  // [5 == 3] - [3 == 3]
  EXPECT_EQ(feature(kRight, kBelow, 5), 0);
  EXPECT_EQ(feature(kLeft, kHere, 3), -1);
  EXPECT_EQ(feature(kOutside, kBelow, 5), -1);  // outside the image reads 0
  EXPECT_EQ(view(-1, 3), 0);
  EXPECT_EQ(view(3, 40), 0);
  // The offsets scale with 1 / d: at 200 mm, 4000 pixel-mm reach 20 px (outside).
  EXPECT_EQ(ContextFeature(20, 20, 1.0f / 200, kRight, kHere, 3, view), -1);
  const float adjacent[4] = {4000, 0, 0, 4000};
  EXPECT_EQ(ContextFeature(20, 20, 1.0f / 400, adjacent, adjacent + 2, 5, view), 0);
}

}  // namespace
}  // namespace handloop::tracker::internal

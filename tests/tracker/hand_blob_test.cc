#include "tracker/hand_blob.h"

#include <gtest/gtest.h>

#include <cmath>

namespace handloop::tracker {
namespace {

TEST(HandBlobTest, FindsTheNearestLargeBlobAndItsAxis) {
  cv::Mat depth = cv::Mat::zeros(240, 320, CV_16UC1);
  depth(cv::Rect(20, 20, 60, 60)).setTo(500);  // far, large
  depth(cv::Rect(200, 100, 5, 5)).setTo(200);  // nearest, but small (25 pixels)
  // Near and elongated along the image diagonal: a band |x - y - 20| <= 6.
  for (int y = 100; y < 200; ++y) {
    for (int x = 100; x < 240; ++x) {
      if (std::abs(x - y - 20) <= 6) depth.at<std::uint16_t>(y, x) = 300;
    }
  }
  const CameraIntrinsics intrinsics;
  const std::optional<HandBlob> blob = FindNearestBlob(depth, intrinsics, 100);
  ASSERT_TRUE(blob.has_value());
  EXPECT_DOUBLE_EQ(blob->mean_depth_mm, 300.0);
  EXPECT_NEAR(blob->centroid.z(), 300.0, 1e-9);
  EXPECT_NEAR(std::abs(std::cos(blob->image_angle - M_PI / 4)), 1.0, 1e-3);
  EXPECT_GT(blob->elongation, 5.0);
  const double x = blob->image_centre.x(), y = blob->image_centre.y();
  EXPECT_NEAR(blob->centroid.x(), (x - intrinsics.cx) * 300.0 / intrinsics.fx, 1e-9);
  EXPECT_NEAR(blob->centroid.y(), (y - intrinsics.cy) * 300.0 / intrinsics.fy, 1e-9);
}

TEST(HandBlobTest, DepthStepsSplitBlobs) {
  cv::Mat depth = cv::Mat::zeros(100, 100, CV_16UC1);
  depth(cv::Rect(10, 10, 40, 40)).setTo(300);
  depth(cv::Rect(50, 10, 40, 40)).setTo(400);  // touching in the image, 100 mm behind
  const std::optional<HandBlob> blob = FindNearestBlob(depth, CameraIntrinsics(), 100);
  ASSERT_TRUE(blob.has_value());
  EXPECT_EQ(blob->pixels, 1600);
  EXPECT_DOUBLE_EQ(blob->mean_depth_mm, 300.0);
  // A gentle slope stays one blob.
  for (int x = 0; x < 100; ++x) depth.col(x).setTo(300 + 2 * x);
  EXPECT_EQ(FindNearestBlob(depth, CameraIntrinsics(), 100)->pixels, 10000);
}

TEST(HandBlobTest, NothingWithoutABlobLargeEnough) {
  cv::Mat depth = cv::Mat::zeros(100, 100, CV_16UC1);
  EXPECT_FALSE(FindNearestBlob(depth, CameraIntrinsics(), 1).has_value());
  depth(cv::Rect(0, 0, 9, 9)).setTo(300);
  EXPECT_FALSE(FindNearestBlob(depth, CameraIntrinsics(), 82).has_value());
  EXPECT_TRUE(FindNearestBlob(depth, CameraIntrinsics(), 81).has_value());
  EXPECT_THROW(FindNearestBlob(cv::Mat::zeros(10, 10, CV_32F), CameraIntrinsics(), 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace handloop::tracker

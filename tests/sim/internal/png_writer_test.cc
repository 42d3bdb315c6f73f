#include "sim/internal/png_writer.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

namespace handloop::sim::internal {
namespace {

cv::Mat Decode(const std::string& bytes) {
  return cv::imdecode(std::vector<std::uint8_t>(bytes.begin(), bytes.end()), cv::IMREAD_UNCHANGED);
}

TEST(PngWriterTest, EveryLevelDecodesToTheSameImage) {
  cv::Mat depth(240, 320, CV_16UC1, cv::Scalar(0));
  cv::Mat labels(240, 320, CV_8UC1, cv::Scalar(0));
  for (int v = 60; v < 180; ++v) {
    for (int u = 100; u < 220; ++u) {
      depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(380 + (u * 7 + v * 3) % 41);
      labels.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(1 + (u / 10) % 12);
    }
  }
  depth.at<std::uint16_t>(0, 0) = 65535;  // both bytes matter: the byte order is checked
  depth.at<std::uint16_t>(0, 1) = 32001;
  for (const int level : {0, 1, 6, 9}) {
    const cv::Mat depth_back = Decode(EncodePng(depth, level));
    const cv::Mat labels_back = Decode(EncodePng(labels, level));
    ASSERT_EQ(depth_back.type(), CV_16UC1) << level;
    ASSERT_EQ(labels_back.type(), CV_8UC1) << level;
    EXPECT_EQ(cv::norm(depth_back, depth, cv::NORM_INF), 0.0) << level;
    EXPECT_EQ(cv::norm(labels_back, labels, cv::NORM_INF), 0.0) << level;
  }
  EXPECT_LT(EncodePng(depth, 1).size(), EncodePng(depth, 0).size() / 2);
  EXPECT_GT(EncodePng(depth, 0).size(), depth.total() * 2);  // stored, not compressed
}

TEST(PngWriterTest, ColourImagesDecodeInOpenCvOrder) {
  cv::Mat image(5, 7, CV_8UC3);
  cv::randu(image, 0, 255);
  const std::string png = EncodePng(image, 6);
  const cv::Mat back = Decode(png);
  ASSERT_EQ(back.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace handloop::sim::internal

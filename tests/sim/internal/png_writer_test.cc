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

// Level 0's direct writer must give libpng's bytes: random pixels with zero runs of
// every length (the checksums' shortcuts), at sizes that split rows across deflate
// blocks and IDAT chunks differently.
TEST(PngWriterTest, StoredGreyImagesAreLibpngsBytes) {
  cv::RNG rng(7);
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(320, 240), cv::Size(7, 300),
                              cv::Size(1000, 90), cv::Size(33000, 3), cv::Size(64, 64)}) {
    for (const int type : {CV_8UC1, CV_16UC1}) {
      cv::Mat image(size, type);
      rng.fill(image, cv::RNG::UNIFORM, 0, type == CV_8UC1 ? 256 : 65536);
      for (int run = 0; run < 50; ++run) {
        const int y = rng.uniform(0, size.height);
        const int x = rng.uniform(0, size.width);
        const int length = rng.uniform(1, std::max(2, size.width * size.height / 4));
        const int end = std::min(static_cast<int>(image.total()), y * size.width + x + length);
        image.reshape(1, 1).colRange(y * size.width + x, end).setTo(0);
      }
      EXPECT_EQ(EncodePng(image, 0), EncodePngThroughLibpng(image, 0)) << size << " " << type;
      const cv::Mat zeros = cv::Mat::zeros(size, type);
      EXPECT_EQ(EncodePng(zeros, 0), EncodePngThroughLibpng(zeros, 0)) << size << " " << type;
    }
  }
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

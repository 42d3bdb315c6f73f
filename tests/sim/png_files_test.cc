#include "sim/png_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "sim/input_error.h"
#include "tests/sim/test_hands.h"

namespace handloop::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string MessageOf(const fs::path& file) {
  try {
    ReadGreyPng(file);
  } catch (const InputError& error) {
    return error.what();
  }
  return "(accepted)";
}

// What OpenCV writes, we read; what we write, OpenCV reads: the same pixels.
TEST(PngFilesTest, ReadsAndWritesWhatOpenCvDoes) {
  const fs::path dir = testing::FreshTempDir("png_files");
  cv::Mat depth(30, 40, CV_16UC1);
  cv::randu(depth, 0, 65535);
  ASSERT_TRUE(cv::imwrite((dir / "opencv.png").string(), depth));
  EXPECT_EQ(cv::norm(ReadGreyPng(dir / "opencv.png"), depth, cv::NORM_INF), 0.0);
  const std::string bytes = EncodePng(depth);
  std::ofstream(dir / "ours.png", std::ios::binary) << bytes;
  EXPECT_EQ(
      cv::norm(cv::imread((dir / "ours.png").string(), cv::IMREAD_UNCHANGED), depth, cv::NORM_INF),
      0.0);
}

TEST(PngFilesTest, RefusesMissingAndColourFilesNamingThem) {
  const fs::path dir = testing::FreshTempDir("png_files_bad");
  EXPECT_THAT(MessageOf(dir / "missing.png"),
              HasSubstr("cannot read " + (dir / "missing.png").string()));
  ASSERT_TRUE(
      cv::imwrite((dir / "colour.png").string(), cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3))));
  EXPECT_THAT(MessageOf(dir / "colour.png"), HasSubstr("colour.png: not a grey PNG"));
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_32FC1, cv::Scalar(1))), InputError);
}

}  // namespace
}  // namespace handloop::sim

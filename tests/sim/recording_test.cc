#include "sim/recording.h"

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

void WriteDepth(const fs::path& file, int width = 320, int height = 240) {
  fs::create_directories(file.parent_path());
  ASSERT_TRUE(cv::imwrite(file.string(), cv::Mat(height, width, CV_16UC1, cv::Scalar(400))));
}

TEST(RecordingTest, PlainFoldersAreReadInNumberOrderAtTheirFrameRate) {
  const fs::path dir = testing::FreshTempDir("recording_plain");
  for (const char* name : {"10", "2", "1", "9"})
    WriteDepth(dir / "depth" / (std::string(name) + ".png"));
  const Recording recording = LoadRecording(dir);
  EXPECT_EQ(recording.layout, "png");
  ASSERT_EQ(recording.frames.size(), 4u);
  std::vector<std::string> names;
  for (const RecordedFrame& frame : recording.frames) names.push_back(frame.depth->stem().string());
  EXPECT_EQ(names, (std::vector<std::string>{"1", "2", "9", "10"}));
  EXPECT_DOUBLE_EQ(recording.frames[3].timestamp_s, 3.0 / 30.0);
  EXPECT_DOUBLE_EQ(LoadRecording(dir, 50.0).frames[3].timestamp_s, 3.0 / 50.0);
  EXPECT_FALSE(recording.intrinsics_from_recording);  // the Senz3D default
  EXPECT_EQ(recording.intrinsics.width, 320);
}

TEST(RecordingTest, Dexter1LayoutIsFoundUnderTofDepthAt25Fps) {
  const fs::path dir = testing::FreshTempDir("recording_dexter1");
  WriteDepth(dir / "tof" / "depth" / "000.png");
  WriteDepth(dir / "tof" / "depth" / "001.png");
  const Recording recording = LoadRecording(dir);
  EXPECT_EQ(recording.layout, "dexter1");
  EXPECT_DOUBLE_EQ(recording.fps, 25.0);
  EXPECT_DOUBLE_EQ(recording.frames[1].timestamp_s, 0.04);
}

TEST(RecordingTest, Pos3dMarksUnlabelledFramesAndFillsOnlyFingertips) {
  const fs::path dir = testing::FreshTempDir("recording_pos3d");
  std::ofstream(dir / "Pos3D.txt") << "1 2 300 4 5 300 7 8 300 10 11 300 13 14 300\n"
                                      "3.2001e+07;3.2001e+07;3.2001e+07;3.2001e+07;3.2001e+07;"
                                      "3.2001e+07;3.2001e+07;3.2001e+07;3.2001e+07;3.2001e+07;"
                                      "3.2001e+07;3.2001e+07;3.2001e+07;3.2001e+07;3.2001e+07\n";
  const Annotations annotations = LoadAnnotations(dir / "Pos3D.txt", 3);
  EXPECT_EQ(annotations.format, "dexter1_pos3d");
  EXPECT_EQ(annotations.annotated, (std::vector<bool>{true, false, false}));
  EXPECT_EQ(annotations.truth[0][4], Eigen::Vector3d(1, 2, 300));     // thumb tip
  EXPECT_EQ(annotations.truth[0][20], Eigen::Vector3d(13, 14, 300));  // little tip
  EXPECT_TRUE(std::isnan(annotations.truth[0][0].x()));               // the wrist is not annotated
  try {
    LoadAnnotations(dir / "Pos3D.txt", 1);
    FAIL() << "accepted more annotations than frames";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("Pos3D.txt:2: annotation for frame 1, but the recording "
                                        "has 1 frames"));
  }
}

TEST(RecordingTest, IntrinsicsFilesNeedEveryKey) {
  const fs::path dir = testing::FreshTempDir("recording_intrinsics");
  std::ofstream(dir / "camera.json")
      << R"({"width": 640, "height": 480, "fx": 475.9, "fy": 475.9, "cx": 313.7, "cy": 242.8})";
  const CameraIntrinsics intrinsics = LoadIntrinsics(dir / "camera.json");
  EXPECT_EQ(intrinsics.width, 640);
  EXPECT_DOUBLE_EQ(intrinsics.cy, 242.8);
  std::ofstream(dir / "partial.yaml") << "width: 640\nheight: 480\nfx: 1\nfy: 1\ncx: 1\n";
  EXPECT_THROW(LoadIntrinsics(dir / "partial.yaml"), InputError);
  std::ofstream(dir / "extra.yaml")
      << "width: 640\nheight: 480\nfx: 1\nfy: 1\ncx: 1\ncy: 1\nk1: 0\n";
  EXPECT_THROW(LoadIntrinsics(dir / "extra.yaml"), InputError);
}

// Records with members missing or of the wrong type (fuzz/recording_fuzzer.cc): each an
// InputError naming the file and line. A missing member used to be read through
// nlohmann's const operator[], past the end of the object (ASan: heap-buffer-overflow).
TEST(RecordingTest, FrameRecordsWithMissingOrWrongMembersAreRefusedByLine) {
  const fs::path dir = testing::FreshTempDir("recording_bad_records");
  const auto refusal = [&](const std::string& frames) {
    std::ofstream(dir / "frames.jsonl") << frames;
    try {
      LoadRecording(dir);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(refusal("{}\n"),
              HasSubstr("frames.jsonl:1: a frame needs an integer 'frame' and a number"));
  EXPECT_THAT(refusal(R"({"frame": 0})"), HasSubstr("frames.jsonl:1: a frame needs"));
  EXPECT_THAT(refusal(R"({"frame": 0, "timestamp": 0})"),
              HasSubstr("frames.jsonl:1: 'depth' is not a path"));
  EXPECT_THAT(refusal(R"({"frame": 0, "timestamp": 0, "delivered": 1, "depth": "a.png"})"),
              HasSubstr("frames.jsonl:1: 'delivered' is not true or false"));
  EXPECT_THAT(refusal(R"({"frame": 0, "timestamp": 0, "delivered": false, "intrinsics": 3})"),
              HasSubstr("frames.jsonl:1: 'intrinsics' is not an object"));
  // Found by recording_fuzzer in CI: a size beyond int was converted to int (UBSan).
  const std::string intrinsics = R"("fx": 224.5, "fy": 230.5, "cx": 160, "cy": 120}})";
  EXPECT_THAT(refusal(R"({"frame": 0, "timestamp": 0, "delivered": false, "depth": "a.png", )"
                      R"("intrinsics": {"width": 320, "height": 33333333333324.502, )" +
                      intrinsics),
              HasSubstr("frames.jsonl:1: intrinsics.height must be a whole number in [1, 100000]"));
  EXPECT_THAT(refusal(R"({"frame": 0, "timestamp": 0, "delivered": false, "depth": "a.png", )"
                      R"("intrinsics": {"width": 320.5, "height": 240, )" +
                      intrinsics),
              HasSubstr("frames.jsonl:1: intrinsics.width must be a whole number"));

  std::ofstream(dir / "annotations.jsonl") << R"({"frame": 0})"
                                           << "\n";
  try {
    LoadAnnotations(dir / "annotations.jsonl", 4);
    FAIL() << "read an annotation without keypoints";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("annotations.jsonl:1: 'keypoints_camera_mm' must be 21"));
  }
  std::ofstream(dir / "annotations.jsonl") << "[1, 2]\n";
  EXPECT_THROW(LoadAnnotations(dir / "annotations.jsonl", 4), InputError);
}

}  // namespace
}  // namespace handloop::sim

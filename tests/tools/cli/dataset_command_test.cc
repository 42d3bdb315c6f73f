// handloop dataset end to end: the files of an item, --pcd, resuming, shards then
// --finalize, bad input with exit 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/sim/test_hands.h"
#include "tests/tools/cli/cli_runner.h"

namespace handloop::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

using testing::ReadText;
using Result = testing::CliResult;
using testing::RunHandloop;

class DatasetCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = sim::testing::FreshTempDir(
        std::string("dataset_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    // One shape: the test builds one rig.
    std::ofstream(dir_ / "set.yaml") << "seed: 3\nshapes: [default]\n";
  }
  std::string Dataset(const std::string& arguments) const {
    return "dataset --config " + (dir_ / "set.yaml").string() + " " + arguments;
  }
  fs::path dir_;
};

TEST_F(DatasetCommandTest, WritesDepthLabelsAnnotationsAndPointClouds) {
  const fs::path out = dir_ / "set";
  const Result result = RunHandloop(Dataset("--count 6 --pcd --out " + out.string()));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("6 items, 6 made"));
  const cv::Mat depth = cv::imread((out / "depth" / "00000002.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat labels =
      cv::imread((out / "labels" / "00000002.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(depth.type(), CV_16UC1);
  EXPECT_EQ(labels.type(), CV_8UC1);
  EXPECT_EQ(depth.size(), cv::Size(320, 240));
  const std::string pcd = ReadText(out / "pcd" / "00000002.pcd");
  EXPECT_THAT(pcd, HasSubstr("FIELDS x y z label"));
  EXPECT_THAT(pcd, HasSubstr("WIDTH 320"));
  EXPECT_THAT(pcd, HasSubstr("HEIGHT 240"));
  std::ifstream annotations(out / "annotations.jsonl");
  std::string line;
  int count = 0;
  while (std::getline(annotations, line)) {
    const json item = json::parse(line);
    EXPECT_EQ(item["item"], count);
    EXPECT_EQ(item["keypoints_camera_mm"].size(), 21u);
    EXPECT_EQ(item["keypoints_pixels"].size(), 21u);
    EXPECT_EQ(item["pose"].size(), 26u);
    EXPECT_EQ(item["sensor"]["name"], "senz3d");
    ++count;
  }
  EXPECT_EQ(count, 6);
  // The manifest lists the clouds with their checksums.
  EXPECT_THAT(ReadText(out / "manifest.jsonl"),
              HasSubstr("\"pcd\":{\"path\":\"pcd/00000000.pcd\",\"xxh3\""));
  // Running again finds everything made.
  const Result again = RunHandloop(Dataset("--count 6 --pcd --out " + out.string()));
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_THAT(again.output, HasSubstr("0 made, 6 already there"));
}

TEST_F(DatasetCommandTest, ShardsThenFinalizeEqualOneRun) {
  const fs::path whole = dir_ / "whole", parts = dir_ / "parts";
  const Result one = RunHandloop(Dataset("--count 8 --out " + whole.string()));
  ASSERT_EQ(one.exit_code, 0) << one.output;
  ASSERT_EQ(RunHandloop(Dataset("--count 8 --shard 2/2 --out " + parts.string())).exit_code, 0);
  Result early = RunHandloop("dataset --finalize --out " + parts.string());
  EXPECT_EQ(early.exit_code, 2);
  EXPECT_THAT(early.output, HasSubstr("4 of 8 items not made yet: 0 2 4 6"));
  ASSERT_EQ(RunHandloop(Dataset("--count 8 --shard 1/2 --out " + parts.string())).exit_code, 0);
  const Result done = RunHandloop("dataset --finalize --verify --out " + parts.string());
  ASSERT_EQ(done.exit_code, 0) << done.output;
  EXPECT_EQ(ReadText(parts / "manifest.jsonl"), ReadText(whole / "manifest.jsonl"));
  // The same checksum printed by both.
  const size_t at = one.output.find("checksum ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_THAT(done.output, HasSubstr(one.output.substr(at, 33)));
}

TEST_F(DatasetCommandTest, BadInputExitsTwoBeforeWritingAnything) {
  const fs::path out = dir_ / "out";
  std::ofstream(dir_ / "bad.yaml") << "seed: 1\nviews: 3\n";
  Result result = RunHandloop("dataset --config " + (dir_ / "bad.yaml").string() +
                              " --count 2 --out " + out.string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("bad.yaml:2"));
  result = RunHandloop(Dataset("--out " + out.string()));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("--count N is required"));
  result = RunHandloop(Dataset("--count 2 --shard 3/2 --out " + out.string()));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("--shard 3/2"));
  result = RunHandloop("dataset --config " + (dir_ / "none.yaml").string() + " --count 2 --out " +
                       out.string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("none.yaml': no such file"));
  EXPECT_FALSE(fs::exists(out));
  // Another config into an existing dataset directory.
  ASSERT_EQ(RunHandloop(Dataset("--count 2 --out " + out.string())).exit_code, 0);
  result = RunHandloop(Dataset("--count 3 --out " + out.string()));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("another config or count"));
}

}  // namespace
}  // namespace handloop::cli

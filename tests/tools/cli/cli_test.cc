// End-to-end tests of the handloop program: outputs, exit codes and bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "sim/rig_io.h"
#include "tests/sim/test_hands.h"
#include "tests/tools/cli/cli_runner.h"

namespace handloop::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using testing::RunHandloop;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        sim::testing::FreshTempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    mesh_ = dir_ + "/box_hand.glb";
    sim::SaveHandMesh(sim::testing::MakeBoxHand(), sim::Side::kRight, mesh_);
  }
  // Runs a render that must fail with exit code 2, a message containing `message`, and
  // no output directory.
  void ExpectBadInput(const std::string& arguments, const std::string& message) {
    const std::string out = dir_ + "/out";
    const testing::CliResult result = RunHandloop("render --out " + out + " " + arguments);
    EXPECT_EQ(result.exit_code, 2) << arguments << "\n" << result.output;
    EXPECT_THAT(result.output, HasSubstr(message)) << arguments;
    EXPECT_FALSE(fs::exists(out)) << arguments;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr("partial")));
    }
  }
  std::string dir_;
  std::string mesh_;
};

TEST_F(CliTest, HelpListsTheSubcommands) {
  const testing::CliResult result = RunHandloop("--help");
  EXPECT_EQ(result.exit_code, 0);
  // Each subcommand on a line of its own under "Subcommands:".
  const size_t list = result.output.find("Subcommands:");
  ASSERT_NE(list, std::string::npos);
  for (const char* command : {"\n  mesh ", "\n  render ", "\n  demo ", "\n  run ", "\n  suite ",
                              "\n  merge ", "\n  compare ", "\n  track "}) {
    EXPECT_THAT(result.output.substr(list), HasSubstr(command));
  }
  EXPECT_EQ(RunHandloop("render --help").exit_code, 0);
  // The commands that run the tracker list its settings.
  for (const char* command : {"run", "suite", "track"}) {
    const testing::CliResult help = RunHandloop(std::string(command) + " --help");
    EXPECT_EQ(help.exit_code, 0) << command;
    EXPECT_THAT(help.output, HasSubstr("Tracker settings (--tracker KEY=VALUE")) << command;
    EXPECT_THAT(help.output, HasSubstr("\n  particles (integer")) << command;
  }
  EXPECT_EQ(RunHandloop("").exit_code, 2);
  EXPECT_EQ(RunHandloop("fly").exit_code, 2);
}

TEST_F(CliTest, RenderWritesDepthLabelsPreviewAndFrames) {
  const std::string out = dir_ + "/render";
  const testing::CliResult result =
      RunHandloop("render --mesh " + mesh_ +
                  " --pose fist --dof index_mcp_flex=10 --frames 2 --wall-mm 600 --sensor ideal"
                  " --out " +
                  out);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  for (const char* file :
       {"depth/000000.png", "depth/000001.png", "labels/000001.png", "preview/000000.png"}) {
    EXPECT_TRUE(fs::exists(out + "/" + file)) << file;
  }
  const cv::Mat depth = cv::imread(out + "/depth/000000.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_16U);
  EXPECT_EQ(depth.cols, 320);
  double min_depth = 0, max_depth = 0;
  cv::minMaxLoc(depth, &min_depth, &max_depth);
  EXPECT_EQ(max_depth, 600);  // the wall, exactly: the ideal sensor adds nothing
  const cv::Mat ideal = cv::imread(out + "/depth_ideal/000000.png", cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cv::countNonZero(ideal != depth), 0);
  const cv::Mat labels = cv::imread(out + "/labels/000000.png", cv::IMREAD_UNCHANGED);
  EXPECT_GT(cv::countNonZero(labels), 200);
  std::ifstream frames(out + "/frames.jsonl");
  std::string line;
  int count = 0;
  while (std::getline(frames, line)) {
    const auto frame = nlohmann::json::parse(line);
    EXPECT_EQ(frame["keypoints_camera_mm"].size(), 21u);
    EXPECT_EQ(frame["pose_world"]["name"], "fist");
    EXPECT_NEAR(frame["pose_world"]["dofs"]["index_mcp_flex"].get<double>(), 10 * M_PI / 180,
                1e-12);
    EXPECT_NEAR(frame["keypoints_camera_mm"][0][2].get<double>(), 400.0, 1e-9);
    ++count;
  }
  EXPECT_EQ(count, 2);
  // An existing output is kept unless --overwrite.
  EXPECT_EQ(RunHandloop("render --mesh " + mesh_ + " --out " + out).exit_code, 2);
  EXPECT_TRUE(fs::exists(out + "/depth/000001.png"));
  EXPECT_EQ(RunHandloop("render --mesh " + mesh_ + " --overwrite --out " + out).exit_code, 0);
  EXPECT_FALSE(fs::exists(out + "/depth/000001.png"));
}

TEST_F(CliTest, OutputWithATrailingSlashIsTheSameDirectory) {
  const std::string out = dir_ + "/slash";
  ASSERT_EQ(RunHandloop("render --mesh " + mesh_ + " --out " + out + "/").exit_code, 0);
  EXPECT_TRUE(fs::exists(out + "/depth/000000.png"));
  std::ofstream(out + "/old.txt") << "old";
  ASSERT_EQ(RunHandloop("render --mesh " + mesh_ + " --frames 2 --overwrite --out " + out + "/")
                .exit_code,
            0);
  EXPECT_TRUE(fs::exists(out + "/depth/000001.png"));
  EXPECT_FALSE(fs::exists(out + "/old.txt"));
  // Nothing hidden (staging or replaced output) is left beside it.
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();
  }
}

TEST_F(CliTest, BadInputGivesOneMessageExitTwoAndNoOutput) {
  ExpectBadInput("--mesh " + dir_ + "/nope.glb", "nope.glb': file not found");
  ExpectBadInput("--mesh " + mesh_ + " --pose thumbs_up", "unknown pose 'thumbs_up'");
  ExpectBadInput("--mesh " + mesh_ + " --dof index_knuckle=3", "unknown DOF 'index_knuckle'");
  ExpectBadInput("--mesh " + mesh_ + " --dof index_pip_flex=170", "outside its limits");
  ExpectBadInput("--mesh " + mesh_ + " --position-mm 1,2",
                 "--position-mm: '1,2' is not 3 comma-separated numbers");
  ExpectBadInput("--mesh " + mesh_ + " --sphere 0,0,300", "--sphere: '0,0,300' is not 4");
  ExpectBadInput("--mesh " + mesh_ + " --sphere 0,0,300,-5", "radius must be > 0");
  ExpectBadInput("--mesh " + mesh_ + " --frames 0", "--frames");
  ExpectBadInput("--mesh " + mesh_ + " --threads many", "--threads");
  ExpectBadInput("--mesh " + mesh_ + " --side middle", "--side");
  std::ofstream(dir_ + "/map.yaml") << "joints:\n  ? [a]\n  : wrist\n";
  ExpectBadInput("--mesh " + mesh_ + " --joint-map " + dir_ + "/map.yaml", "map.yaml': line");
  // The loader's refusals reach the program the same way.
  std::ifstream whole(mesh_, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(whole)),
                          std::istreambuf_iterator<char>());
  std::ofstream(dir_ + "/truncated.glb", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  ExpectBadInput("--mesh " + dir_ + "/truncated.glb", "truncated.glb': not a well-formed GLB");
  std::ofstream(dir_ + "/rigid.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  ExpectBadInput("--mesh " + dir_ + "/rigid.obj", "no skinned mesh");
  sim::RigSaveOptions unmapped;
  unmapped.bone_names[sim::kIndexPip] = "Bone7";
  sim::SaveHandMesh(sim::testing::MakeBoxHand(), sim::Side::kRight, dir_ + "/unmapped.glb",
                    unmapped);
  ExpectBadInput("--mesh " + dir_ + "/unmapped.glb", "bone 'Bone7' maps to no hand joint");
  sim::RigSaveOptions duplicated;
  duplicated.bone_names[sim::kIndexPip] = "index-finger-phalanx-proximal";
  sim::SaveHandMesh(sim::testing::MakeBoxHand(), sim::Side::kRight, dir_ + "/duplicated.glb",
                    duplicated);
  ExpectBadInput("--mesh " + dir_ + "/duplicated.glb", "both map to joint 'index_mcp'");
  std::ofstream(dir_ + "/corrupt.glb") << "glTF this is not";
  ExpectBadInput("--mesh " + dir_ + "/corrupt.glb", "corrupt.glb': not a well-formed GLB");
}

TEST_F(CliTest, RenderAppliesTheSensorModelAndRecordsTheProfile) {
  const std::string out = dir_ + "/sensor";
  const testing::CliResult result =
      RunHandloop("render --mesh " + mesh_ +
                  " --frames 2 --wall-mm 600 --sensor senz3d"
                  " --sensor-set depth_noise_mm_at_300mm=2 --sensor-set invalid_codes=depthsense"
                  " --seed 9 --out " +
                  out);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const cv::Mat first = cv::imread(out + "/depth/000000.png", cv::IMREAD_UNCHANGED);
  const cv::Mat second = cv::imread(out + "/depth/000001.png", cv::IMREAD_UNCHANGED);
  const cv::Mat ideal = cv::imread(out + "/depth_ideal/000000.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(first.type(), CV_16U);
  // Noise: the measured depth differs from the exact one, and from frame to frame.
  EXPECT_GT(cv::countNonZero(first != ideal), 10000);
  EXPECT_GT(cv::countNonZero(first != second), 10000);
  const cv::Mat amplitude = cv::imread(out + "/amplitude/000000.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(amplitude.type(), CV_16U);
  // The wall at 600 mm, albedo 0.8: amplitude 0.8 cos (300 / range)^2 = 0.2 / |d|^3
  // for the ray d = ((x - cx) / fx, (y - cy) / fy, 1), at scale 10000; noise sigma 100,
  // so the mean of 40 pixels is within 5 * 100 / sqrt(40) of it.
  double measured = 0.0, expected = 0.0;
  for (int x = 0; x < 40; ++x) {
    const double dx = (x - 160.0) / 224.502, dy = (5 - 120.0) / 230.494;
    measured += amplitude.at<std::uint16_t>(5, x) / 40.0;
    expected += 2000.0 / std::pow(1.0 + dx * dx + dy * dy, 1.5) / 40.0;
  }
  EXPECT_NEAR(measured, expected, 5.0 * 100.0 / std::sqrt(40.0));
  EXPECT_TRUE(fs::exists(out + "/amplitude/000000_status.png"));
  std::ifstream frames(out + "/frames.jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(frames, line));
  const auto frame = nlohmann::json::parse(line);
  EXPECT_EQ(frame["sensor"]["name"], "senz3d");
  EXPECT_EQ(frame["sensor"]["parameters"]["depth_noise_mm_at_300mm"], 2.0);
  EXPECT_EQ(frame["sensor"]["overrides"].size(), 2u);
  EXPECT_EQ(frame["seed"], 9);
  EXPECT_EQ(frame["delivered"], true);
  // The same seed gives the same bytes; another seed other noise.
  const std::string again = dir_ + "/again";
  ASSERT_EQ(
      RunHandloop("render --mesh " + mesh_ +
                  " --frames 1 --wall-mm 600 --sensor senz3d"
                  " --sensor-set depth_noise_mm_at_300mm=2 --sensor-set invalid_codes=depthsense"
                  " --seed 9 --threads 2 --out " +
                  again)
          .exit_code,
      0);
  EXPECT_EQ(
      cv::countNonZero(cv::imread(again + "/depth/000000.png", cv::IMREAD_UNCHANGED) != first), 0);
}

TEST_F(CliTest, BadSensorInputIsRefused) {
  ExpectBadInput("--mesh " + mesh_ + " --sensor kinect", "unknown sensor profile 'kinect'");
  ExpectBadInput("--mesh " + mesh_ + " --sensor-set gain=2", "unknown sensor key 'gain'");
  ExpectBadInput("--mesh " + mesh_ + " --sensor-set depth_noise_mm_at_300mm=-1",
                 "sensor key 'depth_noise_mm_at_300mm': value -1 is outside [0, 50]");
  ExpectBadInput("--mesh " + mesh_ + " --sensor-set supersample=0",
                 "sensor key 'supersample': value 0 is outside [1, 8]");
  ExpectBadInput("--mesh " + mesh_ + " --sensor-set supersample", "expected KEY=VALUE");
  ExpectBadInput("--mesh " + mesh_ + " --seed minus", "--seed");
  std::ofstream(dir_ + "/profile.yaml") << "parameters:\n  footprint_px: 7\n";
  ExpectBadInput("--mesh " + mesh_ + " --sensor " + dir_ + "/profile.yaml",
                 "profile.yaml:2: sensor key 'footprint_px': value 7 is outside");
}

TEST_F(CliTest, MeshRefusesBadShapeKeysAndWritesNothing) {
  const std::string out = dir_ + "/hand.glb";
  testing::CliResult result = RunHandloop("mesh --out " + out + " --shape lenght_mm=180");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("lenght_mm"));
  result = RunHandloop("mesh --out " + out + " --shape length_mm=5000");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("length_mm"));
  result = RunHandloop("mesh --out " + out + " --shape length_mm");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace handloop::cli

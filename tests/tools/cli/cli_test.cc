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

namespace handloop::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct RunResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// Runs the program with its output in a file of the calling test's own directory
// (ctest runs tests in parallel).
RunResult RunHandloop(const std::string& arguments) {
  const std::string log = ::testing::TempDir() + "/handloop_cli_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".txt";
  const std::string command = std::string(HANDLOOP_CLI) + " " + arguments + " > " + log + " 2>&1";
  const int status = std::system(command.c_str());
  RunResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  result.output = text.str();
  return result;
}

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
    const RunResult result = RunHandloop("render --out " + out + " " + arguments);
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
  const RunResult result = RunHandloop("--help");
  EXPECT_EQ(result.exit_code, 0);
  // Each subcommand on a line of its own under "Subcommands:".
  const size_t list = result.output.find("Subcommands:");
  ASSERT_NE(list, std::string::npos);
  for (const char* command : {"\n  mesh ", "\n  render ", "\n  demo "}) {
    EXPECT_THAT(result.output.substr(list), HasSubstr(command));
  }
  EXPECT_EQ(RunHandloop("render --help").exit_code, 0);
  EXPECT_EQ(RunHandloop("").exit_code, 2);
  EXPECT_EQ(RunHandloop("fly").exit_code, 2);
}

TEST_F(CliTest, RenderWritesDepthLabelsPreviewAndFrames) {
  const std::string out = dir_ + "/render";
  const RunResult result =
      RunHandloop("render --mesh " + mesh_ +
                  " --pose fist --dof index_mcp_flex=10 --frames 2 --wall-mm 600 --out " + out);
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
  EXPECT_EQ(max_depth, 600);  // the wall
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
  ExpectBadInput("--mesh " + dir_ + "/truncated.glb", "truncated.glb': cannot read");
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
  ExpectBadInput("--mesh " + dir_ + "/corrupt.glb", "corrupt.glb': cannot read");
}

TEST_F(CliTest, MeshRefusesBadShapeKeysAndWritesNothing) {
  const std::string out = dir_ + "/hand.glb";
  RunResult result = RunHandloop("mesh --out " + out + " --shape lenght_mm=180");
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

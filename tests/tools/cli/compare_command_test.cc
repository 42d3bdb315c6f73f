// handloop compare end to end: exit 0 without regressions, 1 with, 2 for bad input;
// the markdown file; repeated runs given as --base-run and --candidate-run.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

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

class CompareCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = sim::testing::FreshTempDir(
        std::string("compare_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::ofstream(dir_ / "wave.yaml")
        << "name: wave\nseed: 4\nduration_s: 0.3\nmotion:\n  keyframes:\n"
           "    - {t: 0, pose: open, position_mm: [0, 40, 400]}\n"
           "    - {t: 0.3, pose: relaxed}\ncriteria:\n"
           "  - {metric: tip_error_mm_mean, max: 1000}\n";
  }
  fs::path Run(const std::string& name) {
    const fs::path report = dir_ / name;
    const Result result =
        RunHandloop("run " + (dir_ / "wave.yaml").string() + " --report " + report.string());
    EXPECT_EQ(result.exit_code, 0) << result.output;
    return report;
  }
  fs::path dir_;
};

TEST_F(CompareCommandTest, TheSameTrackerTwiceHasNoRegressions) {
  const fs::path a = Run("a"), b = Run("b"), c = Run("c");
  const fs::path markdown = dir_ / "comment.md";
  // The runs' tracker times are wall-clock (a loaded CI machine made one x1.40
  // slower), so the latency verdict is switched off here: this test is about the
  // accuracy metrics and output hashes, which are deterministic. The latency test
  // itself is covered on fixed timings in report_comparison_test.
  const Result result = RunHandloop("compare " + a.string() + " " + (b / "report.json").string() +
                                    " --base-run " + c.string() + " --candidate-run " + a.string() +
                                    " --latency-min-effect 10 --markdown " + markdown.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("compare: no regressions in 1 scenario"));
  const std::string text = ReadText(markdown);
  EXPECT_THAT(text, HasSubstr("| wave | "));
  EXPECT_THAT(text, HasSubstr("identical"));  // deterministic outputs: the same hash
}

TEST_F(CompareCommandTest, AnAccuracyRegressionExitsOneAndIsNamed) {
  const fs::path base = Run("base");
  // The candidate: the same run with 5 mm more mean tip error and 10 points fewer
  // frames below 30 mm than it measured.
  json worse = json::parse(ReadText(base / "report.json"));
  json& metrics = worse["scenarios"][0]["metrics"];
  metrics["tip_error_mm_mean"] = metrics["tip_error_mm_mean"].get<double>() + 5.0;
  json& pct = metrics["pct_frames_tip_error_below_mm"]["30"];
  pct = pct.get<double>() - 10.0;
  fs::create_directories(dir_ / "worse");
  std::ofstream(dir_ / "worse" / "report.json") << worse.dump(2);

  const fs::path markdown = dir_ / "comment.md";
  Result result = RunHandloop("compare " + base.string() + " " + (dir_ / "worse").string() +
                              " --markdown " + markdown.string());
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_THAT(result.output, HasSubstr("regression: wave: tip_error_mm_mean"));
  EXPECT_THAT(result.output, HasSubstr("regression: wave: pct_frames_tip_error_below_mm.30"));
  EXPECT_THAT(ReadText(markdown), HasSubstr("### Regressions"));
  // The other way round it is an improvement; looser tolerances accept the change.
  EXPECT_EQ(RunHandloop("compare " + (dir_ / "worse").string() + " " + base.string()).exit_code, 0);
  result = RunHandloop("compare " + base.string() + " " + (dir_ / "worse").string() +
                       " --tolerance-mm 6 --tolerance-pct-points 11");
  EXPECT_EQ(result.exit_code, 0) << result.output;
}

TEST_F(CompareCommandTest, BadInputExitsTwoAndWritesNothing) {
  const fs::path base = Run("base");
  const fs::path markdown = dir_ / "comment.md";
  Result result = RunHandloop("compare " + base.string() + " " + (dir_ / "missing").string() +
                              " --markdown " + markdown.string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("missing': no report.json"));
  result = RunHandloop("compare " + base.string() + " " + (dir_ / "wave.yaml").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("wave.yaml: not JSON"));
  result = RunHandloop("compare " + base.string());
  EXPECT_EQ(result.exit_code, 2);
  result = RunHandloop("compare " + base.string() + " " + base.string() + " --latency-alpha 2");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_FALSE(fs::exists(markdown));
}

}  // namespace
}  // namespace handloop::cli

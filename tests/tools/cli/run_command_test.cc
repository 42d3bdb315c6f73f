// handloop run end to end: report.json's schema keys, frames.jsonl, exit codes 0/1/2,
// and no report directory left behind on bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/sim/test_hands.h"
#include "tests/tools/cli/cli_runner.h"

namespace handloop::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using testing::ReadText;
using testing::RunHandloop;

class RunCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = sim::testing::FreshTempDir(
        std::string("run_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  // A 0.25 s scenario (15 frames) of the default hand; criteria from line 7 on.
  std::string Write(const std::string& criteria, const std::string& extra = "") {
    const std::string path = dir_ + "/short.yaml";
    std::ofstream(path) << "name: cli_short\n"
                           "duration_s: 0.25\n"
                           "motion:\n"
                           "  keyframes:\n"
                           "    - {t: 0, pose: open, position_mm: [0, 50, 400]}\n"
                           "criteria:\n"
                        << criteria << extra;
    return path;
  }
  void ExpectNoReport() {
    EXPECT_FALSE(fs::exists(dir_ + "/out"));
    for (const auto& entry : fs::directory_iterator(dir_)) {
      EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr("partial")));
    }
  }
  std::string dir_;
};

TEST_F(RunCommandTest, WritesTheReportAndExitsZeroWhenAsExpected) {
  const std::string scenario = Write("  - {metric: tip_error_mm_mean, max: 1000}\n");
  // One KEY=VALUE per --tracker: the positional scenario may follow it.
  const testing::CliResult result =
      RunHandloop("run --tracker particles=3 " + scenario + " --report " + dir_ + "/out");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("scenario cli_short: passed"));
  const nlohmann::json report = nlohmann::json::parse(ReadText(dir_ + "/out/report.json"));
  EXPECT_EQ(report["schema_version"], 1);
  EXPECT_EQ(report["mode"], "deterministic");
  EXPECT_EQ(report["tracker_overrides"][0], "particles=3");
  for (const char* key : {"git_commit", "compiler", "flags"}) {
    EXPECT_TRUE(report["build"][key].is_string()) << key;
  }
  EXPECT_GE(report["machine"]["cores"].get<int>(), 1);
  EXPECT_TRUE(report["machine"]["cpu_model"].is_string());
  ASSERT_EQ(report["scenarios"].size(), 1u);
  const nlohmann::json& scenario_report = report["scenarios"][0];
  EXPECT_EQ(scenario_report["name"], "cli_short");
  EXPECT_EQ(scenario_report["passed"], true);
  EXPECT_EQ(scenario_report["as_expected"], true);
  EXPECT_EQ(scenario_report["frames"], 15);
  EXPECT_THAT(ReadText(dir_ + "/out/index.html"), HasSubstr("cli_short"));
  const nlohmann::json& metrics = scenario_report["metrics"];
  for (const char* key :
       {"tip_error_mm_mean", "tip_error_mm_median", "tip_error_mm_max", "keypoint_error_mm_mean",
        "frames_lost", "recovery_frames_max", "jitter_mm_per_frame2", "tip_speed_m_per_s_p95",
        "tracker_ms_p95", "tracker_ms_p99", "output_hash"}) {
    EXPECT_TRUE(metrics.contains(key)) << key;
  }
  for (const char* bound : {"15", "20", "25", "30"}) {
    EXPECT_TRUE(metrics["pct_frames_tip_error_below_mm"][bound].is_number()) << bound;
  }
  EXPECT_TRUE(metrics["stage_ms_p95"]["optimization"].is_number());
  EXPECT_GT(metrics["counters_total"]["evaluations"].get<double>(), 0);
  const nlohmann::json& criterion = scenario_report["criteria"][0];
  EXPECT_EQ(criterion["metric"], "tip_error_mm_mean");
  EXPECT_EQ(criterion["bound"]["max"], 1000.0);
  EXPECT_EQ(criterion["passed"], true);
  EXPECT_EQ(criterion["optional"], false);
  EXPECT_EQ(criterion["value"], metrics["tip_error_mm_mean"]);
  EXPECT_EQ(report["summary"]["all_as_expected"], true);

  std::istringstream frames(ReadText(dir_ + "/out/frames.jsonl"));
  std::string line;
  int count = 0;
  while (std::getline(frames, line)) {
    const nlohmann::json frame = nlohmann::json::parse(line);
    EXPECT_EQ(frame["frame"], count);
    EXPECT_EQ(frame["truth_mm"].size(), 21u);
    EXPECT_EQ(frame["estimate_mm"].size(), 21u);
    EXPECT_TRUE(frame["tip_error_mm"].is_number());
    ++count;
  }
  EXPECT_EQ(count, 15);
}

TEST_F(RunCommandTest, ExitsOneWhenTheVerdictIsNotAsExpected) {
  const std::string impossible = "  - {metric: tip_error_mm_mean, max: 0.001}\n";
  testing::CliResult result =
      RunHandloop("run " + Write(impossible) + " --report " + dir_ + "/out");
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_THAT(result.output, HasSubstr("criterion tip_error_mm_mean"));
  EXPECT_THAT(result.output, HasSubstr("short.yaml:7"));
  const nlohmann::json report = nlohmann::json::parse(ReadText(dir_ + "/out/report.json"));
  EXPECT_EQ(report["scenarios"][0]["passed"], false);
  EXPECT_EQ(report["summary"]["unexpected"][0], "cli_short");

  // The same criteria in a scenario written to fail: as expected.
  result = RunHandloop("run " + Write(impossible, "expect: fail\n") + " --report " + dir_ +
                       "/out --overwrite");
  EXPECT_EQ(result.exit_code, 0) << result.output;
}

TEST_F(RunCommandTest, BadInputExitsTwoAndWritesNothing) {
  const std::string out = " --report " + dir_ + "/out";
  testing::CliResult result =
      RunHandloop("run " + Write("  - {metric: tip_error, max: 1}\n") + out);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_THAT(result.output, HasSubstr("short.yaml:7: criteria metric 'tip_error'"));
  ExpectNoReport();

  result = RunHandloop(
      "run " + Write("  - {metric: tip_error_mm_mean, max: 1}\n", "tracker: {particlez: 2}\n") +
      out);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_THAT(result.output, HasSubstr("short.yaml:8: tracker.particlez"));
  ExpectNoReport();

  result = RunHandloop("run " + Write("  - {metric: tip_error_mm_mean, max: 1}\n") + out +
                       " --tracker particles=0");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_THAT(result.output, HasSubstr("--tracker particles=0"));
  ExpectNoReport();

  EXPECT_EQ(RunHandloop("run " + dir_ + "/missing.yaml" + out).exit_code, 2);
  EXPECT_EQ(RunHandloop("run " + dir_ + "/short.yaml").exit_code, 2);  // no --report
  ExpectNoReport();
}

TEST_F(RunCommandTest, ComparesItsScenarioWithTheBaselinesEntryOnly) {
  const std::string scenario = Write("  - {metric: tip_error_mm_mean, max: 1000}\n");
  ASSERT_EQ(RunHandloop("run " + scenario + " --report " + dir_ + "/first").exit_code, 0);
  // A suite baseline holds other scenarios too: they are not missing from one run.
  nlohmann::json baseline = nlohmann::json::parse(ReadText(dir_ + "/first/report.json"));
  nlohmann::json other = baseline["scenarios"][0];
  other["name"] = "another_scenario";
  baseline["scenarios"].push_back(other);
  std::ofstream(dir_ + "/baseline.json") << baseline.dump(2);
  testing::CliResult result = RunHandloop("run " + scenario + " --report " + dir_ +
                                          "/second --baseline " + dir_ + "/baseline.json");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(ReadText(dir_ + "/second/compare.md"), HasSubstr("no regressions in 1 scenario"));

  nlohmann::json& mean = baseline["scenarios"][0]["metrics"]["tip_error_mm_mean"];
  mean = mean.get<double>() - 3.0;
  std::ofstream(dir_ + "/baseline.json") << baseline.dump(2);
  result = RunHandloop("run " + scenario + " --report " + dir_ + "/third --baseline " + dir_ +
                       "/baseline.json");
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_THAT(result.output, HasSubstr("regression: cli_short: tip_error_mm_mean"));

  result = RunHandloop("run " + scenario + " --report " + dir_ + "/out --baseline " + dir_ +
                       "/missing.json");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("missing.json': no report.json"));
  ExpectNoReport();
}

}  // namespace
}  // namespace handloop::cli

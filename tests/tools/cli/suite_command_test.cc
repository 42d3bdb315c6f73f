// handloop suite and merge end to end: name order, JUnit, shards merged equal to one
// run, thread counts that do not change outputs, exit codes 0/1/2, nothing written on
// bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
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
using nlohmann::json;
using ::testing::HasSubstr;

using testing::ReadText;
using Result = testing::CliResult;
using testing::RunHandloop;

json Report(const fs::path& dir) { return json::parse(ReadText(dir / "report.json")); }

bool IsWallClock(const std::string& metric) {
  for (const char* prefix : {"tracker_ms", "stage_ms", "latency_ms", "frames_dropped_busy"}) {
    if (metric.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

// A scenario's deterministic fields: everything but wall-clock metrics and times.
json Deterministic(json scenario) {
  scenario.erase("wall_s");
  json& metrics = scenario["metrics"];
  for (auto it = metrics.begin(); it != metrics.end();) {
    it = IsWallClock(it.key()) ? metrics.erase(it) : std::next(it);
  }
  return scenario;
}

void ExpectSameDeterministicResults(const json& a, const json& b) {
  ASSERT_EQ(a["scenarios"].size(), b["scenarios"].size());
  for (size_t i = 0; i < a["scenarios"].size(); ++i) {
    const json& x = a["scenarios"][i];
    const json& y = b["scenarios"][i];
    EXPECT_EQ(x["name"], y["name"]);
    EXPECT_EQ(x["metrics"]["output_hash"], y["metrics"]["output_hash"]) << x["name"];
    EXPECT_EQ(x["criteria"], y["criteria"]) << x["name"];
    EXPECT_EQ(Deterministic(x), Deterministic(y)) << x["name"];
  }
  json summary_a = a["summary"], summary_b = b["summary"];
  summary_a.erase("wall_s");
  summary_b.erase("wall_s");
  EXPECT_EQ(summary_a, summary_b);
}

class SuiteCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = sim::testing::FreshTempDir(
        std::string("suite_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "suite");
  }
  // A 0.3 s scenario (18 frames) of the default hand, in suite/FILE.
  fs::path Write(const std::string& file, const std::string& name, int seed, int x_mm,
                 const std::string& criteria = "  - {metric: tip_error_mm_mean, max: 1000}\n",
                 const std::string& extra = "") {
    const fs::path path = dir_ / "suite" / file;
    std::ofstream(path) << "name: " << name << "\nseed: " << seed
                        << "\nduration_s: 0.3\nmotion:\n  keyframes:\n"
                           "    - {t: 0, pose: open, position_mm: ["
                        << x_mm << ", 50, 400]}\n    - {t: 0.3, pose: relaxed}\ncriteria:\n"
                        << criteria << extra;
    return path;
  }
  void WriteThree() {
    // File order differs from name order: the report follows the names.
    Write("a.yaml", "charlie", 3, 20);
    Write("b.yaml", "alpha", 1, 0);
    Write("c.yaml", "bravo", 2, -20);
    std::ofstream(dir_ / "suite" / "notes.txt") << "not a scenario\n";
    fs::create_directories(dir_ / "suite" / "nested");
    std::ofstream(dir_ / "suite" / "nested" / "bad.yaml") << "not: [a scenario\n";
  }
  std::string Suite() const { return "suite " + (dir_ / "suite").string() + " --report "; }
  void ExpectNoReport(const fs::path& report) {
    EXPECT_FALSE(fs::exists(report));
    for (const auto& entry : fs::directory_iterator(report.parent_path())) {
      EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr("partial")));
    }
  }
  fs::path dir_;
};

TEST_F(SuiteCommandTest, ReportsEveryScenarioInNameOrderWithJUnit) {
  WriteThree();
  const fs::path out = dir_ / "out";
  const Result result =
      RunHandloop(Suite() + out.string() + " --junit " + (out / "junit.xml").string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const json report = Report(out);
  EXPECT_EQ(report["command"], "suite");
  EXPECT_EQ(report["schema_version"], 1);
  EXPECT_FALSE(report.contains("shard"));
  ASSERT_EQ(report["scenarios"].size(), 3u);
  const std::vector<std::string> names = {"alpha", "bravo", "charlie"};
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(report["scenarios"][i]["name"], names[i]);
    EXPECT_EQ(report["scenarios"][i]["frames"], 18);
    EXPECT_TRUE(fs::is_regular_file(out / "frames" / (names[i] + ".jsonl"))) << names[i];
    EXPECT_THAT(result.output, HasSubstr(names[i]));
  }
  // Printed in name order too.
  EXPECT_LT(result.output.find("alpha"), result.output.find("bravo"));
  EXPECT_LT(result.output.find("bravo"), result.output.find("charlie"));
  EXPECT_EQ(report["summary"]["scenarios"], 3);
  EXPECT_EQ(report["summary"]["all_as_expected"], true);
  EXPECT_THAT(ReadText(out / "frames" / "alpha.jsonl"), HasSubstr("\"scenario\":\"alpha\""));
  // One page for the suite, a section per scenario, with snapshots.
  const std::string page = ReadText(out / "index.html");
  for (const std::string& name : names) EXPECT_THAT(page, HasSubstr(name));
  EXPECT_THAT(page, HasSubstr("data:image/png;base64,"));

  const std::string junit = ReadText(out / "junit.xml");
  EXPECT_THAT(junit, HasSubstr("<testsuite name=\"handloop\" tests=\"3\" failures=\"0\""));
  for (const std::string& name : names) {
    EXPECT_THAT(junit, HasSubstr("<testcase classname=\"handloop.scenario\" name=\"" + name));
  }
  EXPECT_THAT(junit, ::testing::Not(HasSubstr("<failure")));

  // A single file works as a suite; a second run needs --overwrite.
  EXPECT_EQ(
      RunHandloop("suite " + (dir_ / "suite" / "b.yaml").string() + " --report " + out.string())
          .exit_code,
      2);
  ASSERT_EQ(RunHandloop("suite " + (dir_ / "suite" / "b.yaml").string() + " --report " +
                        out.string() + " --overwrite")
                .exit_code,
            0);
  EXPECT_EQ(Report(out)["scenarios"].size(), 1u);
}

TEST_F(SuiteCommandTest, ShardsMergeIntoTheUnshardedReportAndThreadsChangeNothing) {
  WriteThree();
  const fs::path whole = dir_ / "whole", two = dir_ / "two_threads";
  const fs::path shard1 = dir_ / "shard1", shard2 = dir_ / "shard2", merged = dir_ / "merged";
  ASSERT_EQ(RunHandloop(Suite() + whole.string() + " --threads 1").exit_code, 0);
  ASSERT_EQ(RunHandloop(Suite() + two.string() + " --threads 2").exit_code, 0);
  ASSERT_EQ(RunHandloop(Suite() + shard1.string() + " --shard 1/2 --threads 2").exit_code, 0);
  ASSERT_EQ(RunHandloop(Suite() + shard2.string() + " --shard 2/2").exit_code, 0);
  ExpectSameDeterministicResults(Report(whole), Report(two));

  // Index i % 2 == K - 1 in name order: alpha and charlie, then bravo.
  const json first = Report(shard1), second = Report(shard2);
  EXPECT_EQ(first["shard"], json({{"index", 1}, {"count", 2}}));
  ASSERT_EQ(first["scenarios"].size(), 2u);
  EXPECT_EQ(first["scenarios"][0]["name"], "alpha");
  EXPECT_EQ(first["scenarios"][1]["name"], "charlie");
  ASSERT_EQ(second["scenarios"].size(), 1u);
  EXPECT_EQ(second["scenarios"][0]["name"], "bravo");

  // Shards in any order on the command line.
  const Result merge = RunHandloop("merge " + shard2.string() + " " + shard1.string() +
                                   " --report " + merged.string());
  ASSERT_EQ(merge.exit_code, 0) << merge.output;
  const json joined = Report(merged);
  EXPECT_FALSE(joined.contains("shard"));
  EXPECT_EQ(joined["command"], "suite");
  ExpectSameDeterministicResults(Report(whole), joined);
  for (const char* name : {"alpha", "bravo", "charlie"}) {
    const std::string frames = ReadText(merged / "frames" / (std::string(name) + ".jsonl"));
    EXPECT_EQ(std::count(frames.begin(), frames.end(), '\n'), 18) << name;
  }

  // Refused: a shard twice (overlap), a missing shard, another schema.
  Result refused = RunHandloop("merge " + shard1.string() + " " + shard1.string() + " --report " +
                               (dir_ / "m2").string());
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("both shard 1/2"));
  refused = RunHandloop("merge " + shard1.string() + " --report " + (dir_ / "m2").string());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.output, HasSubstr("missing shards: 2/2"));
  refused = RunHandloop("merge " + whole.string() + " " + two.string() + " --report " +
                        (dir_ / "m2").string());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.output, HasSubstr("scenario 'alpha' is in both"));
  json other = Report(shard2);
  other["schema_version"] = 99;
  std::ofstream(shard2 / "report.json") << other.dump(2);
  refused = RunHandloop("merge " + shard1.string() + " " + shard2.string() + " --report " +
                        (dir_ / "m2").string());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.output, HasSubstr("schema_version 99"));
  other["schema_version"] = 1;
  other["build"]["git_commit"] = "someone_else";
  std::ofstream(shard2 / "report.json") << other.dump(2);
  refused = RunHandloop("merge " + shard1.string() + " " + shard2.string() + " --report " +
                        (dir_ / "m2").string());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.output, HasSubstr("build"));
  ExpectNoReport(dir_ / "m2");
}

TEST_F(SuiteCommandTest, AnUnexpectedVerdictExitsOneAndIsAJUnitFailure) {
  Write("a.yaml", "alpha", 1, 0);
  Write("b.yaml", "bravo", 2, 0, "  - {metric: tip_error_mm_mean, max: 0.001}\n");
  Write("c.yaml", "charlie", 3, 0, "  - {metric: tip_error_mm_mean, max: 0.001}\n",
        "expect: fail\n");
  const fs::path out = dir_ / "out", junit = dir_ / "elsewhere" / "junit.xml";
  const Result result = RunHandloop(Suite() + out.string() + " --junit " + junit.string());
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_THAT(result.output, HasSubstr("NOT as expected: bravo"));
  const json report = Report(out);
  EXPECT_EQ(report["summary"]["unexpected"], json::array({"bravo"}));
  const std::string xml = ReadText(junit);
  EXPECT_THAT(xml, HasSubstr("tests=\"3\" failures=\"1\""));
  EXPECT_THAT(xml, HasSubstr("<failure type=\"criteria\" message=\"1 criteria failed: "
                             "tip_error_mm_mean"));
  EXPECT_THAT(xml, HasSubstr("b.yaml:9"));
}

TEST_F(SuiteCommandTest, ABadScenarioRefusesTheWholeSuite) {
  Write("a.yaml", "alpha", 1, 0);
  Write("b.yaml", "bravo", 2, 0, "  - {metric: tip_error, max: 1}\n");
  const fs::path out = dir_ / "out";
  Result result = RunHandloop(Suite() + out.string() + " --junit " + (dir_ / "j.xml").string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_THAT(result.output, HasSubstr("b.yaml:9: criteria metric 'tip_error'"));
  EXPECT_THAT(result.output, ::testing::Not(HasSubstr("alpha")));  // nothing ran
  ExpectNoReport(out);
  EXPECT_FALSE(fs::exists(dir_ / "j.xml"));

  Write("b.yaml", "alpha", 2, 0);  // the same name twice
  result = RunHandloop(Suite() + out.string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("name 'alpha' is also the name in"));
  Write("b.yaml", "bravo", 2, 0, "  - {metric: tip_error_mm_mean, max: 1}\n", "fps: -1\n");
  result = RunHandloop(Suite() + out.string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("b.yaml:10: fps"));
  Write("b.yaml", "bravo", 2, 0);
  EXPECT_EQ(RunHandloop(Suite() + out.string() + " --shard 3/2").exit_code, 2);
  EXPECT_EQ(RunHandloop(Suite() + out.string() + " --shard x").exit_code, 2);
  EXPECT_EQ(
      RunHandloop("suite " + (dir_ / "missing").string() + " --report " + out.string()).exit_code,
      2);
  EXPECT_EQ(RunHandloop(Suite() + out.string() + " --tracker particles=0").exit_code, 2);
  ExpectNoReport(out);
}

TEST_F(SuiteCommandTest, TheBaselineIsRewrittenOnlyOnPurposeAndComparedOtherwise) {
  WriteThree();
  const fs::path baseline = dir_ / "baselines" / "report.json";
  const std::string with_baseline = " --baseline " + baseline.string();
  Result result =
      RunHandloop(Suite() + (dir_ / "first").string() + with_baseline + " --update-baseline");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("rewritten from this run"));
  EXPECT_EQ(ReadText(baseline), ReadText(dir_ / "first" / "report.json"));

  // The same tracker again: nothing regresses, and the markdown says so.
  result = RunHandloop(Suite() + (dir_ / "second").string() + with_baseline);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(ReadText(dir_ / "second" / "compare.md"),
              HasSubstr("## handloop compare: no regressions in 3 scenarios"));

  // A baseline 5 mm better than what the tracker does: the run regressed.
  json better = json::parse(ReadText(baseline));
  json& alpha = better["scenarios"][0]["metrics"]["tip_error_mm_mean"];
  alpha = alpha.get<double>() - 5.0;
  std::ofstream(baseline) << better.dump(2);
  result = RunHandloop(Suite() + (dir_ / "third").string() + with_baseline);
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_THAT(result.output, HasSubstr("regression: alpha: tip_error_mm_mean"));
  EXPECT_THAT(ReadText(dir_ / "third" / "compare.md"), HasSubstr("**regressed**"));

  // Refused before anything runs.
  result = RunHandloop(Suite() + (dir_ / "fourth").string() + " --update-baseline");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("--update-baseline needs --baseline"));
  result = RunHandloop(Suite() + (dir_ / "fourth").string() + with_baseline + " --shard 1/2");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("merge the shards"));
  result = RunHandloop(Suite() + (dir_ / "fourth").string() + " --baseline " +
                       (dir_ / "suite" / "a.yaml").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("a.yaml: not JSON"));
  ExpectNoReport(dir_ / "fourth");
}

}  // namespace
}  // namespace handloop::cli

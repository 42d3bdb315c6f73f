#include "sim/report_comparison.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sim/harness_report.h"
#include "sim/input_error.h"
#include "tests/sim/test_hands.h"

namespace handloop::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int kFrames = 120;

// A scenario result as the harness gives it, with per-frame tracker times
// base_ms(i) * time_scale plus deterministic noise of the given amplitude.
ScenarioResult Result(const std::string& name, double tip_mean, double pct_20, double time_scale,
                      double noise, int noise_seed) {
  ScenarioResult result;
  result.name = name;
  result.file = name + ".yaml";
  result.passed = result.as_expected = true;
  result.metrics.values = {{"tip_error_mm_mean", tip_mean},
                           {"tip_error_mm_median", tip_mean},
                           {"keypoint_error_mm_mean", tip_mean},
                           {"pct_frames_tip_error_below_mm.20", pct_20},
                           {"frames_lost", 0.0},
                           {"loss_events_unrecovered", 0.0},
                           {"tracker_ms_p50", 2.0 * time_scale}};
  result.metrics.output_hash = "fnv1a64:" + std::to_string(static_cast<int>(tip_mean * 100));
  for (int i = 0; i < kFrames; ++i) {
    FrameRecord record;
    record.frame = i;
    record.delivered = record.tracked = true;
    record.output.has_pose = true;
    record.output.status = kStatusTracking;
    // Frames cost differently (poses differ); the noise is a fixed pseudo-random
    // sequence per seed, so two "runs" differ the way repeated measurements do.
    const double jitter = std::sin(12.9898 * (i + 1) * (noise_seed + 1)) * 43758.5453;
    record.output.total_ms =
        (2.0 + 0.5 * std::sin(0.3 * i)) * time_scale + noise * (jitter - std::floor(jitter) - 0.5);
    result.run.frames.push_back(record);
    result.metrics.frames.push_back({true, tip_mean, tip_mean});
  }
  return result;
}

std::string WriteReport(const std::string& name, const std::vector<ScenarioResult>& results,
                        ClockMode mode = ClockMode::kDeterministic) {
  const std::string dir = testing::FreshTempDir(name);
  ReportContext context;
  context.command = "suite";
  context.clock = mode;
  std::ofstream(fs::path(dir) / "report.json") << ReportJson(results, context);
  fs::create_directories(fs::path(dir) / "frames");
  for (const ScenarioResult& result : results) {
    std::ofstream(fs::path(dir) / "frames" / (result.name + ".jsonl")) << FramesJsonl(result);
  }
  return dir;
}

const MetricChange& Change(const ScenarioComparison& scenario, const std::string& metric) {
  for (const MetricChange& change : scenario.metrics) {
    if (change.metric == metric) return change;
  }
  throw std::runtime_error("no metric " + metric);
}

TEST(ReportComparisonTest, ARunAgainstItselfHasNoRegressionsAndIdenticalOutputs) {
  const std::string dir = WriteReport("compare_self", {Result("a", 10, 90, 1, 0.2, 1)});
  const ComparedReport report = LoadComparedReport(dir);
  const ReportComparison comparison = CompareReports(report, report, {});
  ASSERT_EQ(comparison.scenarios.size(), 1u);
  EXPECT_EQ(comparison.regressions, 0);
  EXPECT_TRUE(comparison.scenarios[0].outputs_identical);
  // Identical timings: no frame differs, so there is nothing to rank.
  EXPECT_EQ(comparison.scenarios[0].latency.verdict, LatencyVerdict::kNotCompared);
}

TEST(ReportComparisonTest, AccuracyBeyondTheToleranceRegressesAndWithinItDoesNot) {
  const ComparedReport base = LoadComparedReport(WriteReport(
      "compare_base", {Result("a", 10, 90, 1, 0.2, 1), Result("b", 20, 60, 1, 0.2, 2)}));
  // a: +1.0 mm (allowed max(0.5, 5% of 10) = 0.5); b: +0.9 mm (allowed 1.0), -1.5 points.
  const ComparedReport candidate = LoadComparedReport(WriteReport(
      "compare_candidate", {Result("a", 11, 90, 1, 0.2, 3), Result("b", 20.9, 58.5, 1, 0.2, 4)}));
  const ReportComparison comparison = CompareReports(base, candidate, {});
  ASSERT_EQ(comparison.scenarios.size(), 2u);
  const ScenarioComparison& a = comparison.scenarios[0];
  const ScenarioComparison& b = comparison.scenarios[1];
  EXPECT_TRUE(Change(a, "tip_error_mm_mean").regression);
  EXPECT_DOUBLE_EQ(Change(a, "tip_error_mm_mean").allowed, 0.5);
  EXPECT_FALSE(Change(b, "tip_error_mm_mean").regression);
  EXPECT_DOUBLE_EQ(Change(b, "tip_error_mm_mean").allowed, 1.0);
  EXPECT_FALSE(Change(b, "pct_frames_tip_error_below_mm.20").regression);
  EXPECT_FALSE(a.outputs_identical);
  // a's three error metrics moved by 1 mm: three regressions, nothing else.
  EXPECT_EQ(a.regressions, 3);
  EXPECT_EQ(b.regressions, 0);
  EXPECT_EQ(comparison.regressions, 3);

  ComparisonTolerances strict;
  strict.pct_points = 1.0;
  EXPECT_TRUE(Change(CompareReports(base, candidate, strict).scenarios[1],
                     "pct_frames_tip_error_below_mm.20")
                  .regression);
}

TEST(ReportComparisonTest, AMissingScenarioRegressesAndANewOneDoesNot) {
  const ComparedReport base =
      LoadComparedReport(WriteReport("compare_missing_base", {Result("a", 10, 90, 1, 0.2, 1)}));
  const ComparedReport candidate =
      LoadComparedReport(WriteReport("compare_missing_new", {Result("b", 10, 90, 1, 0.2, 1)}));
  const ReportComparison comparison = CompareReports(base, candidate, {});
  ASSERT_EQ(comparison.scenarios.size(), 2u);
  EXPECT_EQ(comparison.scenarios[0].presence, ScenarioComparison::Presence::kOnlyBase);
  EXPECT_EQ(comparison.scenarios[1].presence, ScenarioComparison::Presence::kOnlyCandidate);
  EXPECT_EQ(comparison.regressions, 1);
}

TEST(ReportComparisonTest, SlowerTrackerGatesOnlyWithRepeatedRuns) {
  const std::string base_1 = WriteReport("compare_time_b1", {Result("a", 10, 90, 1.0, 0.3, 1)});
  const std::string base_2 = WriteReport("compare_time_b2", {Result("a", 10, 90, 1.0, 0.3, 2)});
  const std::string slow_1 = WriteReport("compare_time_s1", {Result("a", 10, 90, 1.3, 0.3, 3)});
  const std::string slow_2 = WriteReport("compare_time_s2", {Result("a", 10, 90, 1.3, 0.3, 4)});

  const ReportComparison once =
      CompareReports(LoadComparedReport(base_1), LoadComparedReport(slow_1), {});
  const LatencyChange& single = once.scenarios[0].latency;
  EXPECT_EQ(single.verdict, LatencyVerdict::kSlower);
  EXPECT_FALSE(single.gating);
  EXPECT_EQ(once.regressions, 0);

  const ReportComparison repeated = CompareReports(LoadComparedReport(base_1, {base_2}),
                                                   LoadComparedReport(slow_1, {slow_2}), {});
  const LatencyChange& latency = repeated.scenarios[0].latency;
  EXPECT_EQ(latency.base_runs, 2);
  EXPECT_EQ(latency.candidate_runs, 2);
  EXPECT_EQ(latency.frames, kFrames);
  EXPECT_EQ(latency.verdict, LatencyVerdict::kSlower);
  EXPECT_TRUE(latency.gating);
  EXPECT_NEAR(latency.median_ratio, 1.3, 0.1);
  EXPECT_LT(latency.p_value, 1e-6);
  EXPECT_EQ(repeated.regressions, 1);
}

TEST(ReportComparisonTest, NoiseAndSmallChangesAreNotLatencyRegressions) {
  const std::string base_1 = WriteReport("compare_noise_b1", {Result("a", 10, 90, 1.0, 0.3, 1)});
  const std::string base_2 = WriteReport("compare_noise_b2", {Result("a", 10, 90, 1.0, 0.3, 2)});
  // The same tracker measured again: only noise differs.
  const std::string same_1 = WriteReport("compare_noise_n1", {Result("a", 10, 90, 1.0, 0.3, 5)});
  const std::string same_2 = WriteReport("compare_noise_n2", {Result("a", 10, 90, 1.0, 0.3, 6)});
  // 4% slower with little noise: significant, but below the 10% minimum effect.
  const std::string bit_1 = WriteReport("compare_noise_s1", {Result("a", 10, 90, 1.04, 0.01, 7)});
  const std::string bit_2 = WriteReport("compare_noise_s2", {Result("a", 10, 90, 1.04, 0.01, 8)});
  const ComparedReport base = LoadComparedReport(base_1, {base_2});

  const LatencyChange noise =
      CompareReports(base, LoadComparedReport(same_1, {same_2}), {}).scenarios[0].latency;
  EXPECT_EQ(noise.verdict, LatencyVerdict::kUnchanged);
  EXPECT_FALSE(noise.regression);

  const ComparedReport quiet_base =
      LoadComparedReport(WriteReport("compare_noise_q1", {Result("a", 10, 90, 1.0, 0.01, 9)}),
                         {WriteReport("compare_noise_q2", {Result("a", 10, 90, 1.0, 0.01, 10)})});
  const LatencyChange small =
      CompareReports(quiet_base, LoadComparedReport(bit_1, {bit_2}), {}).scenarios[0].latency;
  EXPECT_LT(small.p_value, 1e-6);
  EXPECT_NEAR(small.median_ratio, 1.04, 0.01);
  EXPECT_EQ(small.verdict, LatencyVerdict::kUnchanged);
}

TEST(ReportComparisonTest, MarkdownHasTheTableAndNamesEachRegression) {
  const ComparedReport base =
      LoadComparedReport(WriteReport("compare_md_base", {Result("wave", 10, 90, 1, 0.2, 1)}));
  const ComparedReport candidate =
      LoadComparedReport(WriteReport("compare_md_new", {Result("wave", 12, 80, 1, 0.2, 2)}));
  const std::string markdown = ComparisonMarkdown(CompareReports(base, candidate, {}));
  EXPECT_THAT(markdown, HasSubstr("## handloop compare: 4 regressions in 1 scenario"));
  EXPECT_THAT(markdown, HasSubstr("| scenario | tip error mean (mm) |"));
  EXPECT_THAT(markdown, HasSubstr("| wave | **10.00 &rarr; 12.00 (+2.00)** |"));
  EXPECT_THAT(markdown, HasSubstr("- wave: pct_frames_tip_error_below_mm.20 90.00 &rarr; 80.00 "
                                  "(-10.00, allowed -2.00)"));
  EXPECT_THAT(ComparisonText(CompareReports(base, base, {})),
              HasSubstr("compare: no regressions in 1 scenario"));
}

TEST(ReportComparisonTest, RefusesWhatCannotBeCompared) {
  const std::string deterministic = WriteReport("compare_mode_d", {Result("a", 10, 90, 1, 0.2, 1)});
  const std::string realtime =
      WriteReport("compare_mode_r", {Result("a", 10, 90, 1, 0.2, 1)}, ClockMode::kRealtime);
  try {
    CompareReports(LoadComparedReport(deterministic), LoadComparedReport(realtime), {});
    FAIL() << "compared modes";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("mode 'realtime'"));
  }
  // A repeated run must come from the same settings.
  EXPECT_THROW(LoadComparedReport(deterministic, {realtime}), InputError);

  const std::string empty = testing::FreshTempDir("compare_not_a_report");
  try {
    LoadComparedReport(empty);
    FAIL() << "read a directory without a report";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("no report.json"));
  }
  std::ofstream(fs::path(empty) / "report.json") << R"({"tool": "handloop", "schema_version": 9,
      "scenarios": []})";
  try {
    LoadComparedReport(empty);
    FAIL() << "read another schema";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("schema_version 9"));
  }
}

// Reports with members missing or of the wrong type (fuzz/report_comparison_fuzzer.cc).
// A report without "build" or a frame record without "tracker_ms" used to be read
// through nlohmann's const operator[], past the end of the object (ASan:
// heap-buffer-overflow); a wrong type escaped as nlohmann's type_error, naming no file.
TEST(ReportComparisonTest, MissingOrMistypedMembersAreReadSafelyOrRefusedByName) {
  const fs::path dir = testing::FreshTempDir("compare_bad_members");
  std::ofstream(dir / "report.json") << R"({"tool": "handloop", "schema_version": 1,
      "scenarios": [{"name": "a", "metrics": {"tip_error_mm_mean": 3}}]})";
  std::ofstream(dir / "frames.jsonl") << R"({"frame": 0, "tracked": true})"
                                      << "\n"
                                      << R"({"frame": 1, "tracked": true, "tracker_ms": 2})";
  const ComparedReport report = LoadComparedReport(dir);
  EXPECT_EQ(report.git_commit, "unknown");
  EXPECT_EQ(report.cpu_model, "unknown");
  ASSERT_EQ(report.timing_runs.size(), 1u);
  EXPECT_EQ(report.timing_runs[0].at("a").size(), 1u);

  const auto refusal = [&](const std::string& report_json, const std::string& frames) {
    std::ofstream(dir / "report.json") << report_json;
    std::ofstream(dir / "frames.jsonl") << frames;
    try {
      LoadComparedReport(dir);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  const std::string scenario = R"("scenarios": [{"name": "a", "metrics": {}}])";
  EXPECT_THAT(refusal(R"({"tool": 7, "schema_version": 1, )" + scenario + "}", ""),
              HasSubstr("report.json: not a handloop report"));
  EXPECT_THAT(refusal(R"({"tool": "handloop", "schema_version": 1, "scenarios": [{"name": "a",
      "metrics": {}, "passed": 1}]})",
                      ""),
              HasSubstr("report.json: 'passed' is not true or false"));
  EXPECT_THAT(refusal(R"({"tool": "handloop", "schema_version": 1, )" + scenario + "}",
                      R"({"frame": 0, "tracked": "yes"})"),
              HasSubstr("frames.jsonl:1: 'tracked' is not true or false"));
}

}  // namespace
}  // namespace handloop::sim

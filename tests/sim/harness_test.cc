// Harness self-tests with test-only trackers (tests/sim/test_trackers.h): the oracle
// must score exactly 0 and pass, a frozen tracker must fail; criteria, expect: fail,
// lost-frame accounting, dropped frames, determinism across runs and threads.
#include "sim/harness.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "sim/harness_evaluation.h"
#include "sim/harness_metrics.h"
#include "sim/input_error.h"
#include "tests/sim/test_hands.h"
#include "tests/sim/test_trackers.h"

namespace handloop::sim {
namespace {

using ::testing::HasSubstr;

// 0.5 s at 60 fps (30 frames): an open hand closing to a fist while it drifts.
// The criteria start on line 8.
std::string ShortScenario(const std::string& criteria, const std::string& extra = "") {
  return "name: harness_short\n"
         "duration_s: 0.5\n"
         "motion:\n"
         "  keyframes:\n"
         "    - {t: 0, pose: open, position_mm: [0, 50, 400]}\n"
         "    - {t: 0.5, pose: fist, position_mm: [40, 50, 380]}\n"
         "criteria:\n" +
         criteria + extra;
}

const std::string kAccuracyCriteria =
    "  - {metric: tip_error_mm_mean, max: 5}\n"
    "  - {metric: pct_frames_tip_error_below_mm.20, min: 95}\n"
    "  - {metric: tracker_ms_p95, max: 1000}\n";

using testing::BoxRig;

using MakeTracker = std::function<std::unique_ptr<TrackerUnderTest>(const Scenario&)>;

TrackerFactory FactoryOf(const Scenario& scenario, const MakeTracker& make) {
  return [&scenario, make](const TrackerRequest&) { return make(scenario); };
}

std::unique_ptr<TrackerUnderTest> Oracle(const Scenario& scenario) {
  return std::make_unique<testing::OracleTracker>(BoxRig(), scenario);
}
std::unique_ptr<TrackerUnderTest> Frozen(const Scenario& scenario) {
  return std::make_unique<testing::FrozenTracker>(Oracle(scenario));
}

ScenarioResult Evaluate(const Scenario& scenario, const MakeTracker& make,
                        const HarnessOptions& options = {}) {
  return EvaluateScenario(scenario, &BoxRig(), FactoryOf(scenario, make), options);
}

double Metric(const ScenarioResult& result, const std::string& name) {
  const auto found = result.metrics.values.find(name);
  EXPECT_NE(found, result.metrics.values.end()) << name;
  return found == result.metrics.values.end() ? std::nan("") : found->second;
}

TEST(HarnessTest, OracleScoresExactlyZeroAndPassesEveryCriterion) {
  const Scenario scenario = ParseScenario(ShortScenario(kAccuracyCriteria), "short.yaml");
  const ScenarioResult result = Evaluate(scenario, Oracle);
  ASSERT_EQ(result.run.frames.size(), 30u);
  EXPECT_EQ(Metric(result, "frames_tracked"), 30);
  EXPECT_EQ(Metric(result, "frames_scored"), 30);
  for (const char* name :
       {"tip_error_mm_mean", "tip_error_mm_median", "tip_error_mm_max", "keypoint_error_mm_mean",
        "keypoint_error_mm_max", "jitter_mm_per_frame2", "frames_lost", "loss_events"}) {
    EXPECT_EQ(Metric(result, name), 0.0) << name;
  }
  for (const char* bound : {"15", "20", "25", "30"}) {
    EXPECT_EQ(Metric(result, std::string("pct_frames_tip_error_below_mm.") + bound), 100.0);
  }
  EXPECT_GT(Metric(result, "truth_accel_mm_per_frame2"), 0.0);
  EXPECT_GT(Metric(result, "tip_speed_m_per_s_p95"), 0.1);
  EXPECT_EQ(Metric(result, "counters_total.calls"), 30 * 31 / 2);
  ASSERT_EQ(result.criteria.size(), 3u);
  for (const CriterionResult& criterion : result.criteria) {
    EXPECT_TRUE(criterion.passed) << criterion.metric;
  }
  EXPECT_FALSE(result.criteria[0].optional);
  EXPECT_TRUE(result.criteria[2].optional);  // wall clock
  EXPECT_EQ(result.criteria[0].where.line, 8);
  EXPECT_TRUE(result.passed);
  EXPECT_TRUE(result.as_expected);
}

TEST(HarnessTest, FrozenTrackerHasLargeErrorsAndFails) {
  const Scenario scenario = ParseScenario(ShortScenario(kAccuracyCriteria), "short.yaml");
  const ScenarioResult result = Evaluate(scenario, Frozen);
  EXPECT_EQ(result.metrics.frames[0].tip_error_mm, 0.0);  // its first output is right
  EXPECT_GT(Metric(result, "tip_error_mm_mean"), 30.0);
  EXPECT_GT(Metric(result, "tip_error_mm_max"), 60.0);
  EXPECT_LT(Metric(result, "pct_frames_tip_error_below_mm.20"), 50.0);
  EXPECT_LT(Metric(result, "jitter_mm_per_frame2"), 0.0);  // it moves less than the hand
  EXPECT_EQ(result.criteria[0].value, Metric(result, "tip_error_mm_mean"));
  EXPECT_FALSE(result.criteria[0].passed);
  EXPECT_FALSE(result.criteria[1].passed);
  EXPECT_FALSE(result.passed);
  EXPECT_FALSE(result.as_expected);
}

TEST(HarnessTest, ExpectFailIsAsExpectedWhenTheCriteriaFail) {
  const Scenario scenario =
      ParseScenario(ShortScenario(kAccuracyCriteria, "expect: fail\n"), "short.yaml");
  const ScenarioResult frozen = Evaluate(scenario, Frozen);
  EXPECT_FALSE(frozen.passed);
  EXPECT_TRUE(frozen.as_expected);
  const ScenarioResult oracle = Evaluate(scenario, Oracle);
  EXPECT_TRUE(oracle.passed);
  EXPECT_FALSE(oracle.as_expected);
}

TEST(HarnessTest, WallClockCriteriaAreReportedButNeverGate) {
  const Scenario scenario =
      ParseScenario(ShortScenario("  - {metric: tip_error_mm_max, max: 0}\n"
                                  "  - {metric: tracker_ms_max, max: -1}\n"
                                  "  - {metric: counters_total.calls, max: 1, optional: true}\n"),
                    "short.yaml");
  const ScenarioResult result = Evaluate(scenario, Oracle);
  EXPECT_TRUE(result.criteria[0].passed);
  EXPECT_FALSE(result.criteria[1].passed);
  EXPECT_TRUE(result.criteria[1].optional);
  EXPECT_FALSE(result.criteria[2].passed);
  EXPECT_TRUE(result.criteria[2].optional);
  EXPECT_TRUE(result.passed);
}

// optional unset: the harness decides (wall clock optional); explicit false gates a
// wall-clock criterion, explicit true makes an accuracy one optional.
TEST(HarnessTest, ExplicitOptionalFalseMakesAWallClockCriterionGate) {
  const Scenario scenario =
      ParseScenario(ShortScenario("  - {metric: tracker_ms_max, max: -1, optional: false}\n"
                                  "  - {metric: tip_error_mm_max, max: -1, optional: true}\n"
                                  "  - {metric: latency_ms_max, max: -1}\n"),
                    "short.yaml");
  ASSERT_EQ(scenario.criteria[0].optional, false);
  ASSERT_EQ(scenario.criteria[2].optional, std::nullopt);
  const ScenarioResult result = Evaluate(scenario, Oracle);
  EXPECT_FALSE(result.criteria[0].passed);
  EXPECT_FALSE(result.criteria[0].optional);
  EXPECT_TRUE(result.criteria[1].optional);
  EXPECT_TRUE(result.criteria[2].optional);
  EXPECT_FALSE(result.passed);
  // A realtime run never gates, whatever the scenario says.
  EXPECT_TRUE(EvaluateCriteria(scenario, result.metrics, ClockMode::kRealtime)[0].optional);
}

TEST(HarnessTest, UnknownMetricIsRefusedWithTheCriterionsFileAndLine) {
  for (const std::string metric :
       {"tip_error_mean", "pct_frames_tip_error_below_mm.21", "output_hash", "counters_total.quads",
        "stage_ms_p95.optimization"}) {
    const Scenario scenario =
        ParseScenario(ShortScenario(kAccuracyCriteria + "  - {metric: " + metric + ", max: 1}\n"),
                      "dir/short.yaml");
    try {
      Evaluate(scenario, Oracle);
      ADD_FAILURE() << metric << " accepted";
    } catch (const InputError& error) {
      EXPECT_THAT(error.what(), HasSubstr("dir/short.yaml:11:")) << metric;
      EXPECT_THAT(error.what(), HasSubstr("'" + metric + "'"));
      EXPECT_THAT(error.what(), HasSubstr("tip_error_mm_mean"));  // lists the known ones
    }
  }
}

TEST(HarnessTest, ComputesExactlyTheDocumentedMetricNames) {
  const Scenario scenario = ParseScenario(ShortScenario(kAccuracyCriteria), "short.yaml");
  const ScenarioResult result = Evaluate(scenario, [](const Scenario& s) {
    return std::make_unique<testing::DepthCentroidTracker>(s.camera.intrinsics);
  });
  std::vector<std::string> computed;
  for (const auto& entry : result.metrics.values) computed.push_back(entry.first);
  EXPECT_EQ(computed, MetricNames({"scan"}, {"valid_pixels"}));
  EXPECT_THAT(result.metrics.output_hash, ::testing::StartsWith("fnv1a64:"));
  EXPECT_EQ(result.metrics.output_hash.size(), 8u + 16u);
}

TEST(HarnessTest, DroppedFramesNeverReachTheTrackerAndAreNotScored) {
  const Scenario scenario = ParseScenario(
      ShortScenario(kAccuracyCriteria, "sensor: {set: {frame_drop_probability: 0.3}}\n"),
      "short.yaml");
  const ScenarioResult result = Evaluate(scenario, [](const Scenario& s) {
    return std::make_unique<testing::OracleTracker>(BoxRig(), s);
  });
  const double dropped = Metric(result, "frames_dropped_sensor");
  EXPECT_GT(dropped, 0);
  // The oracle counts its calls; the tracker is gone with the run, its last output not.
  std::int64_t calls = 0;
  for (const FrameRecord& frame : result.run.frames) {
    if (frame.tracked) calls = frame.output.counters.at("calls");
  }
  EXPECT_EQ(calls, 30 - dropped);
  EXPECT_EQ(Metric(result, "frames_scored"), 30 - dropped);
  EXPECT_EQ(Metric(result, "tip_error_mm_max"), 0.0);
  for (size_t i = 0; i < result.run.frames.size(); ++i) {
    EXPECT_EQ(result.run.frames[i].tracked, result.run.frames[i].delivered);
    EXPECT_EQ(result.metrics.frames[i].scored, result.run.frames[i].delivered);
  }
}

TEST(HarnessTest, LossEventsAndRecoveryAreCountedInFrames) {
  const Scenario scenario = ParseScenario(ShortScenario(kAccuracyCriteria), "short.yaml");
  // Frames 0-1 lost without a pose, 5-7 lost, 10 lost, 27-29 lost to the end.
  std::string script(30, 't');
  for (int frame : {0, 1}) script[frame] = 'n';
  for (int frame : {5, 6, 7, 10, 27, 28, 29}) script[frame] = 'l';
  for (int frame : {2, 9, 12}) script[frame] = 'r';
  const ScenarioResult result = Evaluate(scenario, [&script](const Scenario& s) {
    return std::make_unique<testing::ScriptedStatusTracker>(BoxRig(), s, script);
  });
  EXPECT_EQ(Metric(result, "frames_without_pose"), 2);
  EXPECT_EQ(Metric(result, "frames_scored"), 28);
  EXPECT_EQ(Metric(result, "frames_lost"), 2 + 3 + 1 + 3);
  EXPECT_EQ(Metric(result, "loss_events"), 4);  // 0-1, 5-7, 10, 27-29
  EXPECT_EQ(Metric(result, "loss_events_unrecovered"), 1);
  EXPECT_EQ(Metric(result, "recovery_frames_max"), 3);
  EXPECT_EQ(Metric(result, "recovery_frames_mean"), (2 + 3 + 1 + 3) / 4.0);
  EXPECT_EQ(Metric(result, "tip_error_mm_max"), 0.0);  // lost frames keep the oracle's pose
}

// What reached a RecordingTracker: kept by the test, since the run's tracker is gone
// when EvaluateScenario returns.
struct SeenFrames {
  std::vector<cv::Size> sizes;
  std::vector<int> valid;  // non-zero pixels
};

// The scripted tracker, recording the size and valid pixels of every depth frame.
class RecordingTracker : public TrackerUnderTest {
 public:
  RecordingTracker(const Scenario& scenario, std::string script, SeenFrames* seen)
      : scripted_(BoxRig(), scenario, std::move(script)), seen_(seen) {}
  TrackerOutput Track(const cv::Mat& depth, double timestamp_s) override {
    seen_->sizes.push_back(depth.size());
    seen_->valid.push_back(cv::countNonZero(depth));
    return scripted_.Track(depth, timestamp_s);
  }
  std::vector<std::string> StageNames() const override { return {}; }
  std::vector<std::string> CounterNames() const override { return scripted_.CounterNames(); }
  std::string Description() const override { return "recording (test only)"; }

 private:
  testing::ScriptedStatusTracker scripted_;
  SeenFrames* seen_;
};

TEST(HarnessTest, FaultsReachTheTrackerAndRecoveryIsCounted) {
  const Scenario scenario =
      ParseScenario(ShortScenario(kAccuracyCriteria,
                                  "faults:\n"
                                  "  - {kind: zero_frame, frame: 10}\n"
                                  "  - {kind: wrong_size, frame: 15, width: 160, height: 120}\n"
                                  "  - {kind: drop, frames: [20, 22]}\n"),
                    "short.yaml");
  // Calls are frames until the drop; call 20 is frame 23. Lost on 10, 11 and 15.
  std::string script(27, 't');
  for (int call : {10, 11, 15}) script[call] = 'l';
  script[12] = script[16] = 'r';
  SeenFrames seen;
  const ScenarioResult result = Evaluate(scenario, [&](const Scenario& s) {
    return std::make_unique<RecordingTracker>(s, script, &seen);
  });
  ASSERT_EQ(seen.sizes.size(), 27u);  // 30 frames, 3 dropped: never passed
  EXPECT_EQ(seen.valid[10], 0);
  EXPECT_GT(seen.valid[9], 0);
  EXPECT_EQ(seen.sizes[15], cv::Size(160, 120));
  EXPECT_EQ(seen.sizes[14], cv::Size(320, 240));
  EXPECT_EQ(Metric(result, "frames_dropped_sensor"), 3);
  EXPECT_EQ(Metric(result, "fault_frames"), 1 + 1 + 3);
  EXPECT_EQ(Metric(result, "fault_frames_lost"), 3);
  // Zero frame: recovery counted from 11, recovered on 12; wrong size: from 16, on 16;
  // drop: from 23, on 23.
  EXPECT_EQ(Metric(result, "fault_recovery_frames_max"), 1);
  EXPECT_EQ(Metric(result, "faults_unrecovered"), 0);
  EXPECT_EQ(Metric(result, "tip_error_mm_after_faults_mean"), 0.0);
}

TEST(HarnessTest, TeleportMovesTheTruthAndATrackerThatMissesItNeverRecovers) {
  const Scenario clean = ParseScenario(ShortScenario(kAccuracyCriteria), "short.yaml");
  const Scenario jumped =
      ParseScenario(ShortScenario(kAccuracyCriteria,
                                  "faults:\n  - {kind: teleport, frame: 12, offset_mm: "
                                  "[90, 0, 0]}\n"),
                    "short.yaml");
  // The oracle follows the scenario's motion, not the fault: 90 mm off from frame 12.
  const auto oracle = [](const Scenario& s) {
    return std::make_unique<testing::OracleTracker>(BoxRig(), s);
  };
  const ScenarioResult a = Evaluate(clean, oracle);
  const ScenarioResult b = Evaluate(jumped, oracle);
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector3d moved = b.run.frames[i].truth[0] - a.run.frames[i].truth[0];
    EXPECT_NEAR(moved.x(), i >= 12 ? 90.0 : 0.0, 1e-9) << i;
    EXPECT_NEAR(b.metrics.frames[i].tip_error_mm, i >= 12 ? 90.0 : 0.0, 1e-6) << i;
  }
  EXPECT_EQ(Metric(b, "faults_unrecovered"), 1);
  EXPECT_EQ(Metric(b, "fault_recovery_frames_max"), 30 - 12);
  EXPECT_TRUE(std::isnan(Metric(b, "tip_error_mm_after_faults_mean")));
  EXPECT_EQ(Metric(a, "fault_recovery_frames_max"), 0);
  EXPECT_EQ(Metric(a, "tip_error_mm_after_faults_mean"), Metric(a, "tip_error_mm_mean"));
}

TEST(HarnessTest, OutputHashIsTheSameAcrossRunsAndThreadCounts) {
  const Scenario scenario = ParseScenario(
      ShortScenario(kAccuracyCriteria, "scene: {planes: [{distance_mm: 600}]}\n"), "short.yaml");
  auto centroid = [](const Scenario& s) {
    return std::make_unique<testing::DepthCentroidTracker>(s.camera.intrinsics);
  };
  HarnessOptions two;
  two.threads = 2;
  const ScenarioResult first = Evaluate(scenario, centroid);
  const ScenarioResult again = Evaluate(scenario, centroid);
  const ScenarioResult threaded = Evaluate(scenario, centroid, two);
  EXPECT_EQ(first.metrics.output_hash, again.metrics.output_hash);
  EXPECT_EQ(first.metrics.output_hash, threaded.metrics.output_hash);
  EXPECT_EQ(Metric(first, "tip_error_mm_mean"), Metric(threaded, "tip_error_mm_mean"));
  // And it sees the depth: another seed gives other noise, another hash.
  const Scenario reseeded = ParseScenario(
      ShortScenario(kAccuracyCriteria, "scene: {planes: [{distance_mm: 600}]}\nseed: 2\n"),
      "short.yaml");
  EXPECT_NE(Evaluate(reseeded, centroid).metrics.output_hash, first.metrics.output_hash);
}

TEST(HarnessTest, RealtimeClockTracksOrDropsEveryFrameAndMakesCriteriaOptional) {
  const Scenario scenario =
      ParseScenario(ShortScenario("  - {metric: tip_error_mm_max, max: -1}\n"), "short.yaml");
  HarnessOptions realtime;
  realtime.clock = ClockMode::kRealtime;
  const ScenarioResult result = Evaluate(scenario, Oracle, realtime);
  EXPECT_EQ(Metric(result, "frames_tracked") + Metric(result, "frames_dropped_busy") +
                Metric(result, "frames_dropped_sensor"),
            30);
  EXPECT_GT(Metric(result, "frames_tracked"), 0);
  EXPECT_GE(Metric(result, "latency_ms_p50"), 0.0);
  EXPECT_EQ(Metric(result, "tip_error_mm_max"), 0.0);
  EXPECT_TRUE(result.criteria[0].optional);
  EXPECT_TRUE(result.passed);
  // The sensor clock runs at 60 Hz: 30 frames take about half a second.
  EXPECT_GT(result.run.wall_s, 0.45);
}

TEST(HarnessTest, PercentileInterpolatesBetweenOrderStatistics) {
  EXPECT_EQ(Percentile({3, 1, 2}, 0.5), 2.0);
  EXPECT_EQ(Percentile({4, 1, 2, 3}, 0.5), 2.5);
  EXPECT_EQ(Percentile({0, 10}, 0.95), 9.5);
  EXPECT_EQ(Percentile({7}, 0.99), 7.0);
  EXPECT_TRUE(std::isnan(Percentile({}, 0.5)));
}

}  // namespace
}  // namespace handloop::sim

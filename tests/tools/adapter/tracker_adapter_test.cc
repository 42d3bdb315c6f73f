// The real tracker in the closed loop through its adapter: end to end on a short
// scenario, bitwise determinism across runs and thread counts, refused settings.
#include "tools/adapter/tracker_adapter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "sim/harness_evaluation.h"
#include "sim/input_error.h"
#include "sim/scenario_rig.h"
#include "tests/sim/test_helpers.h"

namespace handloop::adapter {
namespace {

using sim::testing::InputErrorMessage;

using ::testing::HasSubstr;

// 0.5 s: the default hand, open, drifting and starting to curl. Tracker keys from
// line 8 on.
std::string ShortScenario(const std::string& tracker = "  particles: 2\n  lost_frames: 4\n") {
  return "name: adapter_short\n"
         "duration_s: 0.5\n"
         "motion:\n"
         "  keyframes:\n"
         "    - {t: 0, pose: open, position_mm: [0, 50, 400]}\n"
         "    - {t: 0.5, pose: relaxed, position_mm: [20, 50, 390]}\n"
         "tracker:\n" +
         tracker +
         "criteria:\n"
         "  - {metric: tip_error_mm_mean, max: 1000}\n"
         "  - {metric: counters_total.evaluations, min: 1}\n";
}

const sim::HandRig& DefaultRig() {
  static const sim::HandRig rig = sim::BuildScenarioRig(sim::ScenarioHand());
  return rig;
}

sim::ScenarioResult RunLoop(const sim::Scenario& scenario,
                            const sim::HarnessOptions& options = {}) {
  return sim::EvaluateScenario(scenario, &DefaultRig(), RealTrackerFactory(), options);
}

TEST(TrackerAdapterTest, RealTrackerRunsAShortScenarioEndToEnd) {
  const sim::Scenario scenario = sim::ParseScenario(ShortScenario(), "short.yaml");
  const sim::ScenarioResult result = RunLoop(scenario);
  ASSERT_EQ(result.run.frames.size(), 30u);
  for (const sim::FrameRecord& record : result.run.frames) {
    ASSERT_TRUE(record.tracked);
    EXPECT_THAT(record.output.status, ::testing::AnyOf("tracking", "lost", "reinitialized"));
    EXPECT_GT(record.output.counters.at("quads"), 0);
  }
  EXPECT_EQ(result.run.frames[0].output.status, "reinitialized");
  const double tip_error = result.metrics.values.at("tip_error_mm_mean");
  EXPECT_TRUE(std::isfinite(tip_error));
  EXPECT_LT(tip_error, 60.0);
  EXPECT_TRUE(std::isfinite(result.metrics.values.at("tracker_ms_p95")));
  EXPECT_GT(result.metrics.values.at("counters_total.initialization_trials"), 0);
  EXPECT_TRUE(result.passed);
  EXPECT_THAT(result.run.tracker_description, HasSubstr("lost_frames=4"));
  // Late fusion by default: the forest (HANDLOOP_FOREST, the tests' own) labelled the
  // quads of every frame.
  for (const sim::FrameRecord& record : result.run.frames) {
    EXPECT_GT(record.output.counters.at("labelled_pixels"), 0);
    EXPECT_GT(record.output.counters.at("hand_quads"), 0);
  }
}

TEST(TrackerAdapterTest, LateFusionWithoutAForestIsRefusedNamingIt) {
  const sim::Scenario scenario = sim::ParseScenario(
      ShortScenario("  particles: 2\n  forest: /nonexistent/x.forest\n"), "dir/short.yaml");
  const std::string message = InputErrorMessage([&] { RunLoop(scenario); });
  EXPECT_THAT(message, HasSubstr("dir/short.yaml: tracker: decision forest /nonexistent/x.forest"));
  EXPECT_THAT(message, HasSubstr("mode=depth_only"));
  // Depth-only needs none.
  const sim::Scenario depth_only = sim::ParseScenario(
      ShortScenario("  mode: depth_only\n  forest: /nonexistent/x.forest\n"), "short.yaml");
  const sim::ScenarioResult result = RunLoop(depth_only);
  EXPECT_EQ(result.run.frames[0].output.counters.at("labelled_pixels"), 0);
}

TEST(TrackerAdapterTest, TheDefaultForestIsTheEnvironmentsWhenSet) {
  const char* saved = std::getenv("HANDLOOP_FOREST");
  const std::string restore = saved != nullptr ? saved : "";
  setenv("HANDLOOP_FOREST", "/some/where.forest", 1);
  EXPECT_EQ(DefaultForestPath(), "/some/where.forest");
  unsetenv("HANDLOOP_FOREST");
  EXPECT_THAT(DefaultForestPath(), HasSubstr("default.forest"));
  if (saved != nullptr) setenv("HANDLOOP_FOREST", restore.c_str(), 1);
}

TEST(TrackerAdapterTest, OutputHashIsTheSameAcrossRunsAndThreadCounts) {
  const sim::Scenario scenario = sim::ParseScenario(ShortScenario(), "short.yaml");
  sim::HarnessOptions two;
  two.threads = 2;  // renderer, sensor and the tracker's particles
  const sim::ScenarioResult first = RunLoop(scenario);
  const sim::ScenarioResult again = RunLoop(scenario);
  const sim::ScenarioResult threaded = RunLoop(scenario, two);
  EXPECT_EQ(first.metrics.output_hash, again.metrics.output_hash);
  EXPECT_EQ(first.metrics.output_hash, threaded.metrics.output_hash);
  EXPECT_EQ(first.metrics.values.at("tip_error_mm_mean"),
            threaded.metrics.values.at("tip_error_mm_mean"));
  EXPECT_THAT(threaded.run.tracker_description, HasSubstr("threads=2"));
}

TEST(TrackerAdapterTest, BadTrackerSettingsAreRefusedWithFileAndLine) {
  const sim::Scenario unknown =
      sim::ParseScenario(ShortScenario("  particles: 2\n  particlez: 3\n"), "dir/short.yaml");
  std::string message = InputErrorMessage([&] { RunLoop(unknown); });
  EXPECT_THAT(message, HasSubstr("dir/short.yaml:9: tracker.particlez:"));
  EXPECT_THAT(message, HasSubstr("unknown tracker key"));

  const sim::Scenario out_of_range =
      sim::ParseScenario(ShortScenario("  particles: 0\n"), "dir/short.yaml");
  EXPECT_THAT(InputErrorMessage([&] { RunLoop(out_of_range); }),
              HasSubstr("dir/short.yaml:8: tracker.particles:"));

  const sim::Scenario good = sim::ParseScenario(ShortScenario(), "dir/short.yaml");
  sim::HarnessOptions options;
  options.tracker_overrides = {"particlez=3"};
  EXPECT_THAT(InputErrorMessage([&] { RunLoop(good, options); }),
              HasSubstr("--tracker particlez=3:"));
  options.tracker_overrides = {"particles"};
  EXPECT_THAT(InputErrorMessage([&] { RunLoop(good, options); }),
              HasSubstr("--tracker particles:"));
}

TEST(TrackerAdapterTest, CommandLineSettingsComeAfterTheScenarios) {
  sim::TrackerRequest request;
  request.overrides = {{"particles", "3"}};
  request.command_line_overrides = {"particles=4"};
  request.threads = 2;
  const tracker::TrackerConfig config = TrackerConfigForRequest(request);
  EXPECT_EQ(config.particles.count, 4);
  EXPECT_EQ(config.threads, 2);
  request.overrides["threads"] = "1";
  EXPECT_EQ(TrackerConfigForRequest(request).threads, 1);
}

}  // namespace
}  // namespace handloop::adapter

// The soak (sim/soak.h) with test-only trackers: it counts what it runs, and its
// flat-memory verdict fails for a tracker that leaks.
#include "sim/soak.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "sim/input_error.h"
#include "tests/sim/test_hands.h"
#include "tests/sim/test_trackers.h"

namespace handloop::sim {
namespace {

using testing::BoxRig;

// 1 s at 60 fps, with two dropped frames.
Scenario ShortScenario() {
  return ParseScenario(
      "name: soak_short\nduration_s: 1\nmotion:\n  keyframes:\n"
      "    - {t: 0, pose: open, position_mm: [0, 50, 400]}\n"
      "    - {t: 1, pose: fist}\n"
      "faults:\n  - {kind: drop, frames: [20, 21]}\n",
      "soak.yaml");
}

// The oracle's output, keeping (and touching) another megabyte every frame.
class LeakingTracker : public TrackerUnderTest {
 public:
  explicit LeakingTracker(const Scenario& scenario) : oracle_(BoxRig(), scenario) {}
  TrackerOutput Track(const cv::Mat& depth, double timestamp_s) override {
    leaked_.push_back(std::make_unique<char[]>(kLeak));
    std::memset(leaked_.back().get(), 1, kLeak);
    return oracle_.Track(depth, timestamp_s);
  }
  std::vector<std::string> StageNames() const override { return {}; }
  std::vector<std::string> CounterNames() const override { return oracle_.CounterNames(); }
  std::string Description() const override { return "leaking (test only)"; }

 private:
  static constexpr size_t kLeak = 1 << 20;
  testing::OracleTracker oracle_;
  std::vector<std::unique_ptr<char[]>> leaked_;
};

TEST(SoakTest, RunsEveryFrameAndMeasuresMemory) {
  const Scenario scenario = ShortScenario();
  testing::OracleTracker oracle(BoxRig(), scenario);
  SoakOptions options;
  options.frames = 60;
  const SoakResult result = RunSoak(scenario, BoxRig(), &oracle, options);
  ASSERT_EQ(result.frames.size(), 60u);
  EXPECT_EQ(result.warmup_frames, 6);
  EXPECT_EQ(oracle.calls(), 58);  // the two dropped frames are not tracked
  EXPECT_FALSE(result.frames[20].delivered);
  EXPECT_TRUE(std::isnan(result.frames[20].tip_error_mm));
  EXPECT_NEAR(result.tip_error_mm_mean, 0.0, 1e-9);
  EXPECT_GT(result.rss_start_mb, 1.0);
  EXPECT_GE(result.rss_max_mb, result.rss_end_mb);
  EXPECT_TRUE(result.rss_flat) << result.rss_growth_mb << " MB";
  EXPECT_EQ(result.frames_lost, 0);
}

TEST(SoakTest, MemoryThatGrowsFailsTheVerdict) {
  const Scenario scenario = ShortScenario();
  LeakingTracker leaking(scenario);
  SoakOptions options;
  options.frames = 60;
  options.rss_growth_bound_mb = 16.0;
  const SoakResult result = RunSoak(scenario, BoxRig(), &leaking, options);
  // 52 tracked frames after warm-up, a megabyte each.
  EXPECT_GT(result.rss_growth_mb, 40.0);
  EXPECT_FALSE(result.rss_flat);
}

TEST(SoakTest, RestartsTheMotionAfterTheLastFrame) {
  const Scenario scenario = ShortScenario();
  testing::OracleTracker oracle(BoxRig(), scenario);
  SoakOptions options;
  options.frames = 130;  // the scenario's 60 frames, twice, and 10 more
  const SoakResult result = RunSoak(scenario, BoxRig(), &oracle, options);
  EXPECT_EQ(oracle.calls(), 130 - 4);  // the drops (20, 21, 80, 81) repeat with the motion
  EXPECT_FALSE(result.frames[80].delivered);
}

TEST(SoakTest, RefusesTooFewFramesAndTooLongAWarmUp) {
  const Scenario scenario = ShortScenario();
  testing::OracleTracker oracle(BoxRig(), scenario);
  SoakOptions options;
  options.frames = 5;
  EXPECT_THROW(RunSoak(scenario, BoxRig(), &oracle, options), InputError);
  options.frames = 20;
  options.warmup_frames = 20;
  EXPECT_THROW(RunSoak(scenario, BoxRig(), &oracle, options), InputError);
}

}  // namespace
}  // namespace handloop::sim

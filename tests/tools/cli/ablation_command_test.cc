// handloop ablation end to end on a short scenario: the document, its figures and its
// JSON; every planned run there; bad input writes nothing.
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
using ::testing::HasSubstr;
using testing::ReadText;
using testing::RunHandloop;

class AblationCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = sim::testing::FreshTempDir(
        std::string("ablation_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    scenario_ = dir_ + "/short.yaml";
    std::ofstream(scenario_) << "name: ablation_short\n"
                                "duration_s: 0.2\n"
                                "motion:\n"
                                "  keyframes:\n"
                                "    - {t: 0, pose: open, position_mm: [0, 50, 400]}\n"
                                "    - {t: 0.2, pose: relaxed, position_mm: [10, 50, 390]}\n"
                                "criteria:\n"
                                "  - {metric: tip_error_mm_mean, max: 1000}\n";
  }
  std::string dir_;
  std::string scenario_;
};

TEST_F(AblationCommandTest, WritesTheTablesFiguresAndEveryRun) {
  const auto result = RunHandloop("ablation " + scenario_ + " --out " + dir_ +
                                  "/out --particles 1 --particles 2 --iterations 5");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string md = ReadText(dir_ + "/out/ablation.md");
  for (const char* words :
       {"## ablation_short", "| depth-only, E_sim only |", "| late fusion, all terms |",
        "figure6_ablation_short.svg", "figure5_particles_ablation_short.svg",
        "figure5_iterations_ablation_short.svg"}) {
    EXPECT_THAT(md, HasSubstr(words));
  }
  for (const char* figure : {"figure6_ablation_short.svg", "figure5_particles_ablation_short.svg",
                             "figure5_iterations_ablation_short.svg"}) {
    EXPECT_THAT(ReadText(dir_ + "/out/" + figure), HasSubstr("<polyline"));
  }
  // 4 term variants; particles 1 (depth-only only) and 2 (both); iterations 5 (both).
  const auto runs = nlohmann::json::parse(ReadText(dir_ + "/out/ablation.json"));
  ASSERT_EQ(runs.size(), 4u + 3u + 2u);
  int late_fusion = 0;
  for (const auto& run : runs) {
    EXPECT_TRUE(run["metrics"]["tip_error_mm_mean"].is_number()) << run.dump();
    late_fusion += run["tracker"].get<std::string>().find("mode=depth_only") == std::string::npos;
  }
  EXPECT_EQ(late_fusion, 2 + 1 + 1);
  // E_sim alone really switched the other terms off.
  EXPECT_THAT(runs[0]["tracker"].get<std::string>(), HasSubstr("weight_collision=0"));
}

TEST_F(AblationCommandTest, BadInputExitsTwoAndWritesNothing) {
  auto result = RunHandloop("ablation " + dir_ + "/missing.yaml --out " + dir_ + "/out");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("missing.yaml"));
  result = RunHandloop("ablation " + scenario_ + " --out " + dir_ + "/out --tracker particlez=2");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("particlez"));
  EXPECT_FALSE(fs::exists(dir_ + "/out"));
}

}  // namespace
}  // namespace handloop::cli

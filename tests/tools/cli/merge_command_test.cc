// handloop merge on damaged shard reports (fuzz/merge_fuzzer.cc): every one refused with
// exit 2 and a message naming the file, nothing written. Suites merged whole are in
// suite_command_test.cc.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/sim/test_hands.h"
#include "tests/tools/cli/cli_runner.h"

namespace handloop::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::RunHandloop;

class MergeCommandTest : public ::testing::Test {
 protected:
  // A directory per test: CTest runs this fixture's tests at the same time.
  void SetUp() override {
    dir_ =
        sim::testing::FreshTempDir(std::string("merge_command_") +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }

  // Merges one shard holding `report` (and a frames.jsonl); expects the refusal.
  std::string Refusal(const std::string& report) {
    const fs::path shard = dir_ / "shard";
    fs::create_directories(shard);
    std::ofstream(shard / "report.json") << report;
    std::ofstream(shard / "frames.jsonl") << R"({"frame": 0})"
                                          << "\n";
    const testing::CliResult result =
        RunHandloop("merge " + shard.string() + " --report " + (dir_ / "merged").string());
    EXPECT_EQ(result.exit_code, 2) << result.output;
    EXPECT_FALSE(fs::exists(dir_ / "merged"));
    return result.output;
  }

  fs::path dir_;
};

TEST_F(MergeCommandTest, DamagedShardReportsAreRefusedByName) {
  const std::string head = R"({"tool": "handloop", "schema_version": 1, )";
  EXPECT_THAT(Refusal("[1, 2]"), HasSubstr("report.json: not a handloop report"));
  EXPECT_THAT(Refusal(head + R"("scenarios": [7]})"),
              HasSubstr("report.json: a scenario without a name of [a-z0-9_]+"));
  EXPECT_THAT(Refusal(head + R"("scenarios": [{"name": "a", "passed": 1}]})"),
              HasSubstr("report.json: 'passed' is not true or false"));
  EXPECT_THAT(Refusal(head + R"("scenarios": [{"name": "a"}], "shard": 3})"),
              HasSubstr("report.json: 'shard' needs an integer index and count"));
  EXPECT_THAT(Refusal(head + R"("scenarios": [{"name": "a"}], "shard": {"index": 1}})"),
              HasSubstr("'shard' needs an integer index and count"));
}

// A scenario name becomes frames/NAME.jsonl in the output: a name that is a path would
// have copied the shard's frames outside the report directory.
TEST_F(MergeCommandTest, ScenarioNamesThatArePathsAreRefused) {
  const std::string head = R"({"tool": "handloop", "schema_version": 1, )";
  EXPECT_THAT(Refusal(head + R"("scenarios": [{"name": "../../escaped"}]})"),
              HasSubstr("a scenario without a name of [a-z0-9_]+"));
  EXPECT_FALSE(fs::exists(dir_ / "escaped.jsonl"));
  EXPECT_THAT(Refusal(head + R"("scenarios": [{"name": ""}]})"),
              HasSubstr("a scenario without a name"));
}

// Members the merge only reads when present: a report without "build" or "summary"
// merges (they used to be read through nlohmann's const operator[], past the end of
// the object).
TEST_F(MergeCommandTest, OptionalMembersMayBeMissing) {
  const fs::path shard = dir_ / "minimal";
  fs::create_directories(shard);
  std::ofstream(shard / "report.json")
      << R"({"tool": "handloop", "schema_version": 1, "scenarios": [{"name": "a",
            "passed": true, "as_expected": true}]})";
  std::ofstream(shard / "frames.jsonl") << R"({"frame": 0})"
                                        << "\n";
  const testing::CliResult result =
      RunHandloop("merge " + shard.string() + " --report " + (dir_ / "merged").string());
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "merged" / "frames" / "a.jsonl"));
}

}  // namespace
}  // namespace handloop::cli

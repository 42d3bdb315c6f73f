#include "tools/cli/staged_directory.h"

#include <gtest/gtest.h>

#include <fstream>

#include "sim/input_error.h"
#include "tests/sim/test_hands.h"

namespace handloop::cli {
namespace {

namespace fs = std::filesystem;

bool HasHiddenEntries(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename().string()[0] == '.') return true;
  }
  return false;
}

TEST(StagedDirectory, NothingAppearsUnlessCommitted) {
  const fs::path dir = sim::testing::FreshTempDir("staged_uncommitted");
  {
    StagedDirectory output(dir / "out", false);
    std::ofstream(output.Subdirectory("depth") / "000000.png") << "half";
    EXPECT_FALSE(fs::exists(dir / "out"));
  }  // a failure before Commit: the staging is removed
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_FALSE(HasHiddenEntries(dir));
}

TEST(StagedDirectory, CommitReplacesOnlyWhenAskedAndLeavesNothingBehind) {
  const fs::path dir = sim::testing::FreshTempDir("staged_commit");
  {
    StagedDirectory output(dir / "out", false);
    std::ofstream(output.path() / "first.txt") << "1";
    output.Commit();
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "first.txt"));
  EXPECT_THROW(StagedDirectory(dir / "out", false), sim::InputError);
  {
    StagedDirectory output(dir / "out/", true);  // the same directory
    std::ofstream(output.path() / "second.txt") << "2";
    EXPECT_TRUE(fs::exists(dir / "out" / "first.txt"));  // untouched until Commit
    output.Commit();
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "first.txt"));
  EXPECT_TRUE(fs::exists(dir / "out" / "second.txt"));
  EXPECT_FALSE(HasHiddenEntries(dir));
}

TEST(StagedDirectory, RefusesTargetsThatAreNotReplaceableDirectories) {
  const fs::path dir = sim::testing::FreshTempDir("staged_refuse");
  std::ofstream(dir / "file") << "x";
  EXPECT_THROW(StagedDirectory(dir / "file", true), sim::InputError);
  EXPECT_THROW(StagedDirectory("/", true), sim::InputError);
  EXPECT_TRUE(fs::exists(dir / "file"));
}

}  // namespace
}  // namespace handloop::cli

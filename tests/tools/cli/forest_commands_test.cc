// handloop train-forest, merge-forest and eval-forest end to end: trees trained as
// separate jobs merge into the forest one job trains, byte for byte; bad models refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/sim/test_hands.h"
#include "tests/tools/cli/cli_runner.h"

namespace handloop::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using testing::ReadText;
using Result = testing::CliResult;
using testing::RunHandloop;

TEST(ForestCommandsTest, TreesTrainedApartMergeIntoTheForestTrainedAtOnce) {
  const fs::path dir = sim::testing::FreshTempDir("forest_commands");
  std::ofstream(dir / "set.yaml") << "seed: 5\nshapes: [default]\n";
  ASSERT_EQ(RunHandloop("dataset --config " + (dir / "set.yaml").string() + " --count 6 --out " +
                        (dir / "data").string())
                .exit_code,
            0);
  const std::string data = " --data " + (dir / "data").string();
  const std::string small = " --max-depth 8 --pixels-per-image 200 --offsets-per-node 20";
  Result result = RunHandloop("train-forest" + data + small + " --trees 2 --threads 2 --out " +
                              (dir / "both.model").string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("2 tree(s) on 6 images"));
  for (const char* tree : {"0", "1"}) {
    ASSERT_EQ(
        RunHandloop("train-forest" + data + small + " --tree " + tree + " --threads 1 --out " +
                    (dir / (std::string("tree") + tree + ".model")).string())
            .exit_code,
        0);
  }
  // Any order on the command line: the trees go in tree order.
  result =
      RunHandloop("merge-forest " + (dir / "tree1.model").string() + " " +
                  (dir / "tree0.model").string() + " --out " + (dir / "merged.model").string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(ReadText(dir / "merged.model"), ReadText(dir / "both.model"));

  result = RunHandloop("eval-forest --model " + (dir / "merged.model").string() + data +
                       " --overlays " + (dir / "overlays").string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("hand-part accuracy (truth 1-12)"));
  EXPECT_THAT(result.output, HasSubstr("foreground accuracy (truth 0-12)"));
  EXPECT_THAT(result.output, HasSubstr("confusion"));
  EXPECT_TRUE(fs::is_regular_file(dir / "overlays" / "overlay_00.png"));

  // Refused: a tree twice, another config, a damaged or foreign file.
  result = RunHandloop("merge-forest " + (dir / "tree0.model").string() + " " +
                       (dir / "both.model").string() + " --out " + (dir / "bad.model").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("tree 0 is in more than one input"));
  ASSERT_EQ(RunHandloop("train-forest" + data +
                        " --max-depth 3 --pixels-per-image 50 "
                        "--offsets-per-node 5 --tree 1 --out " +
                        (dir / "other.model").string())
                .exit_code,
            0);
  result = RunHandloop("merge-forest " + (dir / "tree0.model").string() + " " +
                       (dir / "other.model").string() + " --out " + (dir / "bad.model").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("another config"));
  std::string bytes = ReadText(dir / "both.model");
  bytes[bytes.size() / 2] ^= 1;
  std::ofstream(dir / "damaged.model", std::ios::binary) << bytes;
  result = RunHandloop("eval-forest --model " + (dir / "damaged.model").string() + data);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("damaged.model: forest model: checksum mismatch"));
  result = RunHandloop("eval-forest --model " + (dir / "set.yaml").string() + data);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("bad magic"));
  EXPECT_FALSE(fs::exists(dir / "bad.model"));
}

}  // namespace
}  // namespace handloop::cli

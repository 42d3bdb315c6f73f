// handloop train-forest, merge-forest and eval-forest end to end: trees trained as
// separate jobs merge into the forest one job trains, byte for byte; bad models refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "tests/sim/test_hands.h"
#include "tests/tools/cli/cli_runner.h"

namespace handloop::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using testing::ReadText;
using Result = testing::CliResult;
using testing::RunHandloop;

// eval-forest's hand pixels by place (inside a part, at a part border, on the outline)
// partition the hand pixels, and their right pixels are the hand-part accuracy's.
void ExpectPlacesAddUpToTheHand(const std::string& output) {
  std::smatch hand, places;
  ASSERT_TRUE(
      std::regex_search(output, hand,
                        std::regex(R"((\d+) of them hand \(truth 1-12\)\n.*accuracy \(truth )"
                                   R"(1-12\) ([0-9.]+)%)")))
      << output;
  ASSERT_TRUE(std::regex_search(
      output, places,
      std::regex(R"(inside a part ([0-9.]+)% \((\d+) pixels\), at a part border ([0-9.]+)% )"
                 R"(\((\d+) pixels\), on the hand's outline ([0-9.]+)% \((\d+) pixels\))")))
      << output;
  long pixels = 0;
  double right = 0.0;
  for (int place = 0; place < 3; ++place) {
    const long count = std::stol(places[2 + 2 * place]);
    pixels += count;
    right += std::stod(places[1 + 2 * place]) / 100.0 * count;
    EXPECT_GT(count, 0) << "place " << place;
  }
  EXPECT_EQ(pixels, std::stol(hand[1]));
  // The percentages are printed to 0.005: the recomposed accuracy is that close.
  EXPECT_NEAR(100.0 * right / pixels, std::stod(hand[2]), 0.01);
}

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
  ExpectPlacesAddUpToTheHand(result.output);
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

// A second stage (--context-trees) trains after its first stage in one job, or on a
// first stage taken from a model: the same bytes either way.
TEST(ForestCommandsTest, ASecondStageTrainsOnItsFirstStageOrOnAGivenOne) {
  const fs::path dir = sim::testing::FreshTempDir("forest_second_stage");
  std::ofstream(dir / "set.yaml") << "seed: 6\nshapes: [default]\n";
  ASSERT_EQ(RunHandloop("dataset --config " + (dir / "set.yaml").string() + " --count 6 --out " +
                        (dir / "data").string())
                .exit_code,
            0);
  const std::string data = " --data " + (dir / "data").string();
  const std::string small =
      " --max-depth 8 --pixels-per-image 200 --offsets-per-node 20 --far-clamp-mm 100";
  Result result =
      RunHandloop("train-forest" + data + small + " --trees 2 --context-trees 1 --out " +
                  (dir / "two_stages.model").string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("tree 2 (stage 1)"));
  EXPECT_THAT(result.output, HasSubstr("3 tree(s) on 6 images"));
  ASSERT_EQ(RunHandloop("train-forest" + data + small + " --trees 2 --out " +
                        (dir / "first.model").string())
                .exit_code,
            0);
  result = RunHandloop("train-forest" + data + small + " --first-stage " +
                       (dir / "first.model").string() + " --context-trees 1 --out " +
                       (dir / "given.model").string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(ReadText(dir / "given.model"), ReadText(dir / "two_stages.model"));

  // eval-forest of the whole forest and of its first stage alone (the first model).
  const auto accuracy = [&](const std::string& model, const std::string& flags) {
    const Result eval = RunHandloop("eval-forest --model " + (dir / model).string() + data + flags);
    EXPECT_EQ(eval.exit_code, 0) << eval.output;
    return eval.output.substr(eval.output.find("hand-part accuracy"));
  };
  EXPECT_EQ(accuracy("two_stages.model", " --first-stage"), accuracy("first.model", ""));
  EXPECT_NE(accuracy("two_stages.model", ""), accuracy("first.model", ""));

  // Refused: a second stage as a --tree job, a first stage that reads depth otherwise.
  result = RunHandloop("train-forest" + data + small + " --tree 2 --context-trees 1 --out " +
                       (dir / "bad.model").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("a second stage trains in one job"));
  result = RunHandloop("train-forest" + data + " --far-clamp-mm 50 --first-stage " +
                       (dir / "first.model").string() + " --context-trees 1 --out " +
                       (dir / "bad.model").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.output, HasSubstr("first.model: its first stage reads depth"));
  EXPECT_FALSE(fs::exists(dir / "bad.model"));
}

}  // namespace
}  // namespace handloop::cli

#include "sim/dataset_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/input_error.h"
#include "tests/sim/test_hands.h"

namespace handloop::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int kCount = 24;

const DatasetGenerator& Generator() {
  static const DatasetGenerator generator = [] {
    DatasetConfig config = DefaultDatasetConfig();
    config.shapes.resize(2);
    config.text = "test config";
    return DatasetGenerator(config);
  }();
  return generator;
}

DatasetJob Job(const fs::path& out, int shard, int shards, int threads) {
  DatasetJob job;
  job.out = out;
  job.count = kCount;
  job.shard_index = shard;
  job.shard_count = shards;
  job.threads = threads;
  return job;
}

std::string ReadAll(const fs::path& file) {
  std::stringstream text;
  text << std::ifstream(file, std::ios::binary).rdbuf();
  return text.str();
}

std::vector<std::string> Lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(DatasetWriterTest, ShardsOnAnyThreadCountMakeExactlyTheSingleRunsDataset) {
  const fs::path whole = testing::FreshTempDir("dataset_whole");
  const fs::path parts = testing::FreshTempDir("dataset_parts");
  const DatasetJobResult result = RunDatasetJob(Generator(), Job(whole, 1, 1, 2));
  EXPECT_EQ(result.made, static_cast<std::uint64_t>(kCount));
  const DatasetSummary single = FinalizeDataset(whole, /*verify_files=*/true);
  EXPECT_EQ(single.items, static_cast<std::uint64_t>(kCount));
  for (int shard = 1; shard <= 3; ++shard) {
    EXPECT_EQ(RunDatasetJob(Generator(), Job(parts, shard, 3, shard % 2 + 1)).made, 8u);
  }
  const DatasetSummary sharded = FinalizeDataset(parts, true);
  EXPECT_EQ(sharded.checksum, single.checksum);
  EXPECT_EQ(Lines(parts / "manifest.jsonl"), Lines(whole / "manifest.jsonl"));
  EXPECT_EQ(Lines(parts / "annotations.jsonl"), Lines(whole / "annotations.jsonl"));
  EXPECT_EQ(Lines(whole / "annotations.jsonl").size(), static_cast<size_t>(kCount));
}

TEST(DatasetWriterTest, AnInterruptedRunResumesAndNeverCountsAHalfWrittenItem) {
  const fs::path clean = testing::FreshTempDir("dataset_clean");
  RunDatasetJob(Generator(), Job(clean, 1, 1, 1));
  const std::string expected = FinalizeDataset(clean, true).checksum;

  // What a kill can leave: the manifest cut after 15 items with a torn 16th line, the
  // 16th item's depth written but its labels only as a partial file.
  const fs::path dir = testing::FreshTempDir("dataset_killed");
  RunDatasetJob(Generator(), Job(dir, 1, 1, 1));
  const fs::path manifest = dir / "manifest" / "shard-1-of-1.jsonl";
  std::vector<std::string> lines = Lines(manifest);
  {
    std::ofstream cut(manifest, std::ios::trunc);
    for (int i = 0; i < 15; ++i) cut << lines[i] << "\n";
    cut << lines[15].substr(0, 40);
  }
  fs::remove(dir / "manifest.jsonl");
  fs::remove(dir / "labels" / "00000015.png");
  std::ofstream(dir / "labels" / ".00000015.png.partial-1") << "half";
  std::ofstream(dir / "depth" / "00000016.png") << "garbage from before";
  EXPECT_THROW(FinalizeDataset(dir, false), InputError);  // incomplete: refused

  const DatasetJobResult resumed = RunDatasetJob(Generator(), Job(dir, 1, 1, 2));
  EXPECT_EQ(resumed.found, 15u);
  EXPECT_EQ(resumed.made, static_cast<std::uint64_t>(kCount - 15));
  EXPECT_EQ(FinalizeDataset(dir, true).checksum, expected);
}

TEST(DatasetWriterTest, RefusesAnotherConfigMissingItemsAndChangedFiles) {
  const fs::path dir = testing::FreshTempDir("dataset_refusals");
  RunDatasetJob(Generator(), Job(dir, 1, 2, 1));
  try {
    FinalizeDataset(dir, false);
    FAIL() << "finalized half a dataset";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("12 of 24 items not made yet: 1 3 5"));
  }
  DatasetJob other = Job(dir, 2, 2, 1);
  other.count = kCount + 1;
  try {
    RunDatasetJob(Generator(), other);
    FAIL() << "mixed two counts in one directory";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("another config or count"));
  }
  RunDatasetJob(Generator(), Job(dir, 2, 2, 1));
  FinalizeDataset(dir, true);
  std::ofstream(dir / "labels" / "00000007.png", std::ios::app) << "x";
  EXPECT_NO_THROW(FinalizeDataset(dir, false));  // without verify, checksums are trusted
  const std::string manifest = ReadAll(dir / "manifest.jsonl");
  try {
    FinalizeDataset(dir, true);
    FAIL() << "missed a changed file";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("00000007.png: checksum does not match"));
  }
  // The refused finalizing left the finalized files as they were, and no temporary.
  EXPECT_EQ(ReadAll(dir / "manifest.jsonl"), manifest);
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".partial-"), std::string::npos)
        << entry.path();
  }
}

TEST(DatasetWriterTest, FinalizingJoinsTheAnnotationsInItemOrderByteForByte) {
  const fs::path dir = testing::FreshTempDir("dataset_annotations");
  RunDatasetJob(Generator(), Job(dir, 1, 1, 2));
  FinalizeDataset(dir, false);
  std::string joined;
  for (int item = 0; item < kCount; ++item) {
    char name[32];
    std::snprintf(name, sizeof name, "annotations/%08d.json", item);
    joined += ReadAll(dir / name);
  }
  // Larger than the finalizing's 64 KB buffer, so it is flushed on the way.
  EXPECT_GT(joined.size(), 64u * 1024u);
  EXPECT_EQ(ReadAll(dir / "annotations.jsonl"), joined);
  EXPECT_EQ(Lines(dir / "manifest.jsonl").size(), static_cast<size_t>(kCount));
}

TEST(DatasetWriterTest, RefusesToResumeOrFinalizeADirectoryOfOtherChecksums) {
  const fs::path dir = testing::FreshTempDir("dataset_old_checksums");
  RunDatasetJob(Generator(), Job(dir, 1, 1, 1));
  // dataset.json as a build from before XXH3 wrote it: no "checksums" key.
  std::string identity = ReadAll(dir / "dataset.json");
  const size_t key = identity.find("\"checksums\"");
  ASSERT_NE(key, std::string::npos);
  identity.erase(key, identity.find('\n', key) + 1 - key);
  std::ofstream(dir / "dataset.json", std::ios::trunc) << identity;
  for (const bool resume : {true, false}) {
    try {
      if (resume) {
        RunDatasetJob(Generator(), Job(dir, 1, 1, 1));
      } else {
        FinalizeDataset(dir, false);
      }
      FAIL() << (resume ? "resumed" : "finalized") << " a dataset with FNV-1a manifests";
    } catch (const InputError& error) {
      EXPECT_THAT(error.what(), HasSubstr("dataset.json: a dataset made by an earlier "
                                          "handloop, whose manifests carry FNV-1a checksums"));
    }
  }
  // A kind this build does not know (a later one's, say).
  std::ofstream(dir / "dataset.json", std::ios::trunc)
      << "{\"checksums\": \"sha256\", \"count\": 24}\n";
  try {
    FinalizeDataset(dir, false);
    FAIL() << "finalized a dataset of unknown checksums";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("manifests carry \"sha256\" checksums, which this "
                                        "handloop does not read"));
  }
}

}  // namespace
}  // namespace handloop::sim

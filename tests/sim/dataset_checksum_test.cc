#include "sim/internal/dataset_checksum.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "sim/internal/fnv1a.h"

namespace handloop::sim::internal {
namespace {

std::string Reference(const std::string& bytes) {
  Fnv1a64 hash;
  hash.Bytes(bytes.data(), bytes.size());
  return hash.Hex();
}

TEST(DatasetChecksumTest, IsFnv1aOnKnownVectors) {
  EXPECT_EQ(DatasetChecksum(""), "fnv1a64:cbf29ce484222325");
  EXPECT_EQ(DatasetChecksum("a"), "fnv1a64:af63dc4c8601ec8c");
  EXPECT_EQ(DatasetChecksum("foobar"), "fnv1a64:85944171f73967e8");
}

TEST(DatasetChecksumTest, EqualsTheBytewiseHashWhateverTheZeroRuns) {
  // Zero runs of every length around the fast path's thresholds, at every alignment,
  // between random bytes (some of them zero too), and a buffer of zeros only.
  std::mt19937 random(7);
  for (int trial = 0; trial < 400; ++trial) {
    std::string bytes;
    const int pieces = 1 + trial % 7;
    for (int piece = 0; piece < pieces; ++piece) {
      const int literal = static_cast<int>(random() % 20);
      for (int i = 0; i < literal; ++i)
        bytes.push_back(static_cast<char>(random() % 4 == 0 ? 0 : random()));
      bytes.append(random() % 3 == 0 ? random() % 2000 : random() % 80, '\0');
    }
    ASSERT_EQ(DatasetChecksum(bytes), Reference(bytes)) << "trial " << trial;
  }
  const std::string zeros(100000, '\0');
  EXPECT_EQ(DatasetChecksum(zeros), Reference(zeros));
  EXPECT_NE(DatasetChecksum(zeros), DatasetChecksum(zeros.substr(1)));
}

TEST(DatasetChecksumTest, ContinuesFromAGivenHash) {
  const std::string first = std::string("depth") + std::string(300, '\0');
  const std::string second = std::string(77, '\0') + "labels";
  const std::uint64_t part = Fnv1a64Fast(first.data(), first.size());
  char text[32];
  std::snprintf(text, sizeof text, "fnv1a64:%016llx",
                static_cast<unsigned long long>(Fnv1a64Fast(second.data(), second.size(), part)));
  EXPECT_EQ(text, Reference(first + second));
}

}  // namespace
}  // namespace handloop::sim::internal

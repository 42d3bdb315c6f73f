#include "sim/internal/dataset_checksum.h"

#include <gtest/gtest.h>

#include <string>

namespace handloop::sim::internal {
namespace {

// Vectors printed by `xxhsum -H3` (Debian's xxhash 0.8.1), the same input on stdin.
TEST(DatasetChecksumTest, IsXxh3OnKnownVectors) {
  EXPECT_EQ(DatasetChecksum(""), "xxh3:2d06800538d394c2");
  EXPECT_EQ(DatasetChecksum("a"), "xxh3:e6c632b61e964e1f");
  EXPECT_EQ(DatasetChecksum("abc"), "xxh3:78af5f94892f3950");
  // Past XXH3's short-input paths: an item's size.
  EXPECT_EQ(DatasetChecksum(std::string(230000, '\0')), "xxh3:837b6321577d169a");
}

TEST(DatasetChecksumTest, TellsApartBuffersThatDifferInOneByteOrInLength) {
  std::string bytes(230000, '\0');  // an item's PNGs are mostly zero runs
  const std::string zeros = DatasetChecksum(bytes);
  EXPECT_NE(zeros, DatasetChecksum(bytes.substr(1)));
  bytes[123457] = 1;
  EXPECT_NE(zeros, DatasetChecksum(bytes));
}

TEST(DatasetChecksumTest, TheStreamHashesEachTextWithItsTerminator) {
  DatasetChecksumStream stream;
  EXPECT_EQ(stream.Hex(), DatasetChecksum(""));
  stream.Text("ab");
  stream.Text("c");
  EXPECT_EQ(stream.Hex(), DatasetChecksum(std::string("ab\0c\0", 5)));
  DatasetChecksumStream joined;
  joined.Text("abc");
  EXPECT_NE(joined.Hex(), stream.Hex());  // the terminators keep the split
}

}  // namespace
}  // namespace handloop::sim::internal

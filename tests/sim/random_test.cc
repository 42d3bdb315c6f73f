#include "sim/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace handloop::sim {
namespace {

TEST(RandomBitsTest, IsAPureFunctionOfItsArguments) {
  const auto a = RandomBits(7, RandomStream::kSensorDepthNoise, 3, 11, 2);
  EXPECT_EQ(a, RandomBits(7, RandomStream::kSensorDepthNoise, 3, 11, 2));
  // Every argument changes the bits.
  EXPECT_NE(a, RandomBits(8, RandomStream::kSensorDepthNoise, 3, 11, 2));
  EXPECT_NE(a, RandomBits(7ull << 32 | 7, RandomStream::kSensorDepthNoise, 3, 11, 2));
  EXPECT_NE(a, RandomBits(7, RandomStream::kSensorEdgeJitter, 3, 11, 2));
  EXPECT_NE(a, RandomBits(7, RandomStream::kSensorDepthNoise, 4, 11, 2));
  EXPECT_NE(a, RandomBits(7, RandomStream::kSensorDepthNoise, 3, 12, 2));
  EXPECT_NE(a, RandomBits(7, RandomStream::kSensorDepthNoise, 3, 11, 3));
}

TEST(RandomBitsTest, MatchesPhilox4x32Reference) {
  // Random123's known-answer test vector for Philox4x32-10 with an all-zero counter
  // and key (kat_vectors: philox4x32 10 0 0 0 0 0 0 -> 6627e8d5 e169c58d bc57ac4c 9b00dbd8).
  // Our counter layout is (index, frame, stream, sub_index) and key (seed lo, hi);
  // stream 0 is not a valid stream value, so it is cast for this check only.
  const auto bits = RandomBits(0, static_cast<RandomStream>(0), 0, 0, 0);
  EXPECT_EQ(bits[0], 0x6627e8d5u);
  EXPECT_EQ(bits[1], 0xe169c58du);
  EXPECT_EQ(bits[2], 0xbc57ac4cu);
  EXPECT_EQ(bits[3], 0x9b00dbd8u);
}

TEST(RandomBitsTest, RunsGiveTheSameBitsAsSingleDraws) {
  // Runs of every length around the vector width, one wrapping the 32-bit index.
  for (const std::uint32_t first : {1000u, 0xFFFFFFF0u}) {
    for (int count = 0; count <= 37; ++count) {
      std::vector<std::uint32_t> words(4 * count);
      RandomBitsRun(0x123456789ULL, RandomStream::kSensorDepthNoise, 5, first, count, words.data());
      for (int i = 0; i < count; ++i) {
        const auto single = RandomBits(0x123456789ULL, RandomStream::kSensorDepthNoise, 5,
                                       first + static_cast<std::uint32_t>(i));
        for (int k = 0; k < 4; ++k) EXPECT_EQ(words[4 * i + k], single[k]) << first << " " << i;
      }
    }
  }
}

TEST(UniformFromBitsTest, StaysInsideTheOpenInterval) {
  EXPECT_GT(UniformFromBits(0), 0.0);
  EXPECT_LT(UniformFromBits(0xFFFFFFFFu), 1.0);
  EXPECT_DOUBLE_EQ(UniformFromBits(0x80000000u), 0.5 + 0.5 / 4294967296.0);
}

TEST(InverseNormalCdfTest, InvertsTheNormalCdf) {
  for (double p :
       {1e-12, 1e-6, 0.001, 0.02, 0.02425, 0.1, 0.3, 0.5, 0.7, 0.97575, 0.999, 1 - 1e-9}) {
    const double x = InverseNormalCdf(p);
    const double cdf = 0.5 * std::erfc(-x / std::sqrt(2.0));
    EXPECT_NEAR(cdf / p, 1.0, 1e-9) << "p = " << p;
  }
  EXPECT_DOUBLE_EQ(InverseNormalCdf(0.5), 0.0);
  EXPECT_NEAR(InverseNormalCdf(0.975), 1.959963984540054, 1e-12);
}

TEST(StandardNormalFrom16BitsTest, TableIsTheNormalAtSixteenBitResolution) {
  double sum = 0.0, sum_squares = 0.0, previous = -10.0;
  for (int i = 0; i < 65536; ++i) {
    const double value = StandardNormalFrom16Bits(static_cast<std::uint16_t>(i));
    EXPECT_GT(value, previous);  // monotone
    previous = value;
    sum += value;
    sum_squares += value * value;
  }
  EXPECT_NEAR(sum / 65536.0, 0.0, 1e-6);
  // Truncation at 4.33 sigma loses a little variance: 0.99998.
  EXPECT_NEAR(sum_squares / 65536.0, 0.99998, 1e-5);
  EXPECT_NEAR(StandardNormalFrom16Bits(65535), 4.325, 0.001);
}

TEST(StandardNormalFromBitsTest, DrawsHaveUnitVariance) {
  // 200,000 draws: the sample variance's standard error is sqrt(2 / n) = 0.0032.
  constexpr int kDraws = 200000;
  double sum = 0.0, sum_squares = 0.0;
  for (int i = 0; i < kDraws / 4; ++i) {
    for (std::uint32_t word : RandomBits(1, RandomStream::kSensorDepthNoise, 0, i)) {
      const double value = StandardNormalFromBits(word);
      sum += value;
      sum_squares += value * value;
    }
  }
  const double mean = sum / kDraws;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(kDraws));
  EXPECT_NEAR(sum_squares / kDraws - mean * mean, 1.0, 5.0 * std::sqrt(2.0 / kDraws));
}

}  // namespace
}  // namespace handloop::sim

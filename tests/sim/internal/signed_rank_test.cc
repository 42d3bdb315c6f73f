#include "sim/internal/signed_rank.h"

#include <gtest/gtest.h>

namespace handloop::sim::internal {
namespace {

TEST(WilcoxonSignedRankTest, MatchesRsNormalApproximationForOneToTen) {
  // R: wilcox.test(1:10, exact = FALSE, correct = TRUE) gives V = 55, p = 0.005922.
  std::vector<double> differences;
  for (int i = 1; i <= 10; ++i) differences.push_back(i);
  const SignedRankResult result = WilcoxonSignedRank(differences);
  EXPECT_EQ(result.pairs, 10);
  EXPECT_DOUBLE_EQ(result.w_plus, 55.0);
  EXPECT_NEAR(result.p_two_sided, 0.005922, 5e-6);
  EXPECT_GT(result.z, 0.0);
}

TEST(WilcoxonSignedRankTest, NegativeShiftGivesTheSamePValueWithTheOtherSign) {
  std::vector<double> up, down;
  for (int i = 1; i <= 30; ++i) {
    up.push_back(0.3 * i - 2.0);
    down.push_back(-(0.3 * i - 2.0));
  }
  const SignedRankResult a = WilcoxonSignedRank(up);
  const SignedRankResult b = WilcoxonSignedRank(down);
  EXPECT_NEAR(a.p_two_sided, b.p_two_sided, 1e-12);
  EXPECT_NEAR(a.z, -b.z, 1e-12);
  EXPECT_GT(a.z, 0.0);
}

TEST(WilcoxonSignedRankTest, SymmetricDifferencesAreNotSignificant) {
  std::vector<double> differences;
  for (int i = 1; i <= 40; ++i) {
    differences.push_back(i);
    differences.push_back(-i);
  }
  const SignedRankResult result = WilcoxonSignedRank(differences);
  EXPECT_EQ(result.pairs, 80);
  EXPECT_NEAR(result.p_two_sided, 1.0, 1e-12);
}

TEST(WilcoxonSignedRankTest, TiesShareTheirMeanRankAndZerosAreDropped) {
  // |d| = 1, 1, 2, 2, 2, 3, ... : ranks 1.5, 1.5, 4, 4, 4, then 6...
  std::vector<double> differences = {0.0, 0.0, 1.0, -1.0, 2.0, 2.0, -2.0};
  for (int i = 3; i <= 10; ++i) differences.push_back(i);
  const SignedRankResult result = WilcoxonSignedRank(differences);
  EXPECT_EQ(result.pairs, 13);
  double expected = 1.5 + 4.0 + 4.0;
  for (int rank = 6; rank <= 13; ++rank) expected += rank;
  EXPECT_DOUBLE_EQ(result.w_plus, expected);
  EXPECT_LT(result.p_two_sided, 0.01);
}

TEST(WilcoxonSignedRankTest, TooFewPairsReportNoEvidence) {
  const SignedRankResult result = WilcoxonSignedRank({1, 2, 3, 4, 5, 6, 7, 8, 9, 0, 0, 0});
  EXPECT_EQ(result.pairs, 9);
  EXPECT_EQ(result.p_two_sided, 1.0);
}

}  // namespace
}  // namespace handloop::sim::internal

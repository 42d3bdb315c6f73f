// The Wilcoxon signed-rank test, for comparing paired timings (handloop compare).
#ifndef HANDLOOP_SIM_INTERNAL_SIGNED_RANK_H_
#define HANDLOOP_SIM_INTERNAL_SIGNED_RANK_H_

#include <vector>

namespace handloop::sim::internal {

struct SignedRankResult {
  int pairs = 0;             // non-zero differences, those the test ranks
  double w_plus = 0.0;       // sum of the ranks of the positive differences
  double z = 0.0;            // normal approximation, with continuity correction
  double p_two_sided = 1.0;  // 1 when there are fewer than kMinSignedRankPairs pairs
};

// Below this many non-zero differences the normal approximation is not trusted and
// the test reports p = 1.
inline constexpr int kMinSignedRankPairs = 10;

// Tests whether paired differences are centred on zero. Zero differences are dropped
// (Wilcoxon's convention); tied magnitudes share their mean rank, and the variance is
// corrected for the ties. Non-finite differences are ignored.
SignedRankResult WilcoxonSignedRank(const std::vector<double>& differences);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_SIGNED_RANK_H_

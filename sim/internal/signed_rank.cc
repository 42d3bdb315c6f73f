#include "sim/internal/signed_rank.h"

#include <algorithm>
#include <cmath>

namespace handloop::sim::internal {

SignedRankResult WilcoxonSignedRank(const std::vector<double>& differences) {
  std::vector<double> nonzero;
  for (double difference : differences) {
    if (std::isfinite(difference) && difference != 0.0) nonzero.push_back(difference);
  }
  SignedRankResult result;
  result.pairs = static_cast<int>(nonzero.size());
  if (result.pairs < kMinSignedRankPairs) return result;

  std::sort(nonzero.begin(), nonzero.end(),
            [](double a, double b) { return std::abs(a) < std::abs(b); });
  const double n = result.pairs;
  double tie_correction = 0.0;  // sum of t^3 - t over groups of tied magnitudes
  for (size_t start = 0; start < nonzero.size();) {
    size_t end = start + 1;
    while (end < nonzero.size() && std::abs(nonzero[end]) == std::abs(nonzero[start])) ++end;
    const double mean_rank = 0.5 * static_cast<double>(start + 1 + end);  // ranks start+1..end
    for (size_t i = start; i < end; ++i) {
      if (nonzero[i] > 0.0) result.w_plus += mean_rank;
    }
    const double tied = static_cast<double>(end - start);
    tie_correction += tied * tied * tied - tied;
    start = end;
  }
  const double mean = n * (n + 1.0) / 4.0;
  const double variance = n * (n + 1.0) * (2.0 * n + 1.0) / 24.0 - tie_correction / 48.0;
  if (variance <= 0.0) return result;
  const double offset = result.w_plus - mean;
  const double corrected = std::max(0.0, std::abs(offset) - 0.5);
  result.z = std::copysign(corrected / std::sqrt(variance), offset);
  result.p_two_sided = std::erfc(std::abs(result.z) / std::sqrt(2.0));
  return result;
}

}  // namespace handloop::sim::internal

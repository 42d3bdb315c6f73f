// GenericFactorPairs (similarity_pairs.h): the per-pair virtual path.
#include <cmath>

#include "tracker/internal/similarity_pairs.h"

namespace handloop::tracker::internal {
namespace {

// Slack on the reach so rounding never culls a pair the exponent test keeps (as in
// the vectorized loops).
constexpr double kReachSlack = 1.0 + 1e-9;

}  // namespace

PairSums GenericFactorPairs(const GaussianGrid& grid, double cutoff, const Projected& p,
                            const SimilarityFactor& factor, const PosedGaussian& model,
                            const std::vector<ImageGaussian>& image, bool gradient,
                            double* explained, const double* slope) {
  const double depth_support = factor.DepthSupport(model);
  PairSums sums;
  const auto span = [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      if (std::abs(p.model_depth - grid.depth()[i]) >= depth_support) continue;
      const double sq = grid.sigma_squared()[i];
      const double du = p.u - grid.x()[i], dv = p.v - grid.y()[i];
      const double inv = 1.0 / (p.sp + sq);
      const double exponent = 0.5 * (du * du + dv * dv) * inv;
      if (!(exponent <= cutoff)) continue;
      ++sums.pairs;
      double d_factor_d_depth = 0.0;
      const double f =
          factor.Factor(model, p.model_depth, image[grid.source(i)], &d_factor_d_depth);
      if (f == 0.0 && d_factor_d_depth == 0.0) continue;
      const double overlap =
          (slope ? slope[i] : 1.0) * 2.0 * M_PI * p.sp * sq * inv * std::exp(-exponent);
      const double weighted = f * overlap;
      if (explained) explained[i] += weighted;
      sums.value += weighted;
      if (!gradient) continue;
      sums.du += weighted * inv * du;
      sums.dv += weighted * inv * dv;
      sums.inv += weighted * inv;
      sums.exponent_inv += weighted * inv * exponent;
      sums.depth += d_factor_d_depth * overlap;
    }
  };
  for (const GaussianGrid::Level& level : grid.levels()) {
    const double reach = std::sqrt(2.0 * (p.sp + level.max_sigma_squared) * cutoff) * kReachSlack;
    grid.ForEachSpan(level, p.u, p.v, reach, span);
  }
  return sums;
}

}  // namespace handloop::tracker::internal

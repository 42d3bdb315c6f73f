#include "tracker/internal/gaussian_row.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "tracker/internal/simd_target.h"
#include "tracker/internal/vec2.h"
#if HANDLOOP_SIMD_AVX2
#include "tracker/internal/vec4.h"
#endif

// Compiled once per instruction set (simd_target.h).
namespace handloop::tracker::internal::HANDLOOP_SIMD_TARGET {
namespace {

// FillGaussianRow's recurrence runs only while every entry's exponent stays below
// this, so that no entry or ratio of entries leaves the normal range.
constexpr double kMaxRowExponent = 600.0;
// Entries per run of the recurrence, each run started by four exps: its rounding
// grows by a few ulp per step (at most about 1e-13 relative).
constexpr int kRun = kGaussianRowPadding;
// Rows this short take an exp per entry.
constexpr int kShortRow = 8;

}  // namespace

// Entries two apart have ratios r_k = g_{k+2} / g_k with r_{k+2} = r_k exp(-8 a step^2),
// so a run takes exps for its first four entries and two multiplies per pair of
// entries after.
void FillGaussianRow(double centre, double origin, double step, int first, int n, double a,
                     double reach, double* row) {
  // The entries' margin covers the rounding of a product by 1 / step.
  const double inv_step = 1.0 / step;
  const double lo = std::floor((centre - reach - origin) * inv_step) - 1.0 - first;
  const double hi = std::ceil((centre + reach - origin) * inv_step) + 1.0 - first;
  const int begin = lo > 0.0 ? static_cast<int>(std::min(lo, static_cast<double>(n))) : 0;
  const int end = hi < n - 1.0 ? (hi >= 0.0 ? static_cast<int>(hi) + 1 : 0) : n;
  std::fill(row, row + begin, 0.0);
  if (begin < end) {
    const auto distance = [&](Vec2 k) { return centre - (origin + step * (first + k)); };
    const Vec2 ends = distance(Vec2{static_cast<double>(begin), end - 1.0});
    const Vec2 end_exponents = a * ends * ends;
    const double ratio_exponent = 8.0 * a * step * step;
    const Vec2 max_exponent = Broadcast(kMaxExponent);
    if (end - begin <= kShortRow ||
        std::max({end_exponents[0], end_exponents[1], ratio_exponent}) > kMaxRowExponent) {
      for (int k = begin; k < end; k += 2) {
        const Vec2 d = distance(Vec2{static_cast<double>(k), k + 1.0});
        Store(row + k, ExpNonPositive(-Min(a * d * d, max_exponent)));
      }
    } else {
      const Vec2 ratio_step = ExpNonPositive(Broadcast(-ratio_exponent));
      int k = begin;
#if HANDLOOP_SIMD_AVX2
      // Two runs at once, the loop below's operations on their lanes (k, k + 1) and
      // (k + kRun, k + kRun + 1): the same bits, and two recurrences to overlap, as
      // each is a chain of dependent multiplies.
      const Vec4 max_exponent4 = Broadcast4(kMaxExponent);
      const Vec4 ratio_step4 = Wide(ratio_step);
      const auto distance4 = [&](Vec4 k) { return centre - (origin + step * (first + k)); };
      for (; k + kRun < end; k += 2 * kRun) {
        const double a0 = k, a1 = k + 1.0, b0 = k + kRun, b1 = k + kRun + 1.0;
        const Vec4 pairs{a0, a1, b0, b1};
        const Vec4 d0 = distance4(pairs), d2 = distance4(pairs + 2.0);
        Vec4 g = ExpNonPositive(-Min(a * d0 * d0, max_exponent4));
        const Vec4 g2 = ExpNonPositive(-Min(a * d2 * d2, max_exponent4));
        Vec4 ratio = g2 / g;
        double* const run_a = row + k;
        double* const run_b = row + k + kRun;
        Store(run_a, Low(g)), Store(run_b, High(g));
        Store(run_a + 2, Low(g2)), Store(run_b + 2, High(g2));
        g = g2;
        for (int j = 4; j < kRun; j += 2) {
          ratio *= ratio_step4;
          g *= ratio;
          Store(run_a + j, Low(g)), Store(run_b + j, High(g));
        }
      }
#endif
      for (; k < end; k += kRun) {
        const Vec2 pair{static_cast<double>(k), k + 1.0};
        const Vec2 d0 = distance(pair), d2 = distance(pair + 2.0);
        Vec2 g = ExpNonPositive(-Min(a * d0 * d0, max_exponent));
        const Vec2 g2 = ExpNonPositive(-Min(a * d2 * d2, max_exponent));
        Vec2 ratio = g2 / g;
        Store(row + k, g);
        Store(row + k + 2, g2);
        g = g2;
        for (int j = 4; j < kRun; j += 2) {
          ratio *= ratio_step;
          g *= ratio;
          Store(row + k + j, g);
        }
      }
    }
  }
  std::fill(row + std::max(begin, end), row + n, 0.0);
}

}  // namespace handloop::tracker::internal::HANDLOOP_SIMD_TARGET

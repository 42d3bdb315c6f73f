// The per-span kernels of E_sim's vectorized pair loops (similarity_pairs.h): one
// model Gaussian's constants, the exponents of a span, and the pairs of a span two
// (with AVX2 four) at a time, for levels of one image sigma (uniform) or of many.
//
// A fragment of similarity_pairs.cc, not a header: included by it alone, once per
// instruction set (simd_target.h), and so inside similarity_pairs_avx2.cc's target
// region. Hence no include guard, and its functions' internal linkage in the target's
// namespace. Never include it before that region.
#ifndef HANDLOOP_TRACKER_INTERNAL_SIMILARITY_PAIRS_CC_
#error "similarity_pair_steps.inc is part of similarity_pairs.cc; include it from there only"
#endif

#include <cmath>

#include "tracker/internal/gaussian_grid.h"
#include "tracker/internal/simd_target.h"
#include "tracker/internal/similarity_pairs.h"
#include "tracker/internal/vec2.h"
#if HANDLOOP_SIMD_AVX2
#include "tracker/internal/vec4.h"
#endif

namespace handloop::tracker::internal::HANDLOOP_SIMD_TARGET {
namespace {

// One model Gaussian's constants for the vectorized loops.
struct LinearModel {
  Vec2 u, v, sp, model_depth, two_pi_sp, support, inv_support, model_label, cutoff;
  Mask2 any_label;
};

LinearModel MakeLinearModel(double cutoff, const Projected& p,
                            const SimilarityFactor::LinearDepthForm& form, double label) {
  LinearModel m;
  m.u = Broadcast(p.u);
  m.v = Broadcast(p.v);
  m.sp = Broadcast(p.sp);
  m.model_depth = Broadcast(p.model_depth);
  m.two_pi_sp = Broadcast(2.0 * M_PI * p.sp);
  m.support = Broadcast(form.support);
  m.inv_support = Broadcast(1.0 / form.support);
  m.model_label = Broadcast(label);
  m.cutoff = Broadcast(cutoff);
  m.any_label = form.match_labels ? Mask2{0, 0} : Mask2{-1, -1};
  return m;
}

// 1 / s and the overlap's scale 2 pi s_p^2 s_q^2 / s of two lanes: per level when every
// image sigma of the level is the same (kUniform), else per lane.
template <bool kUniform>
void InverseAndScale(const LinearModel& m, const double* sqs, int i, Vec2 level_inv,
                     Vec2 level_scale, Vec2* inv, Vec2* scale) {
  if constexpr (kUniform) {
    *inv = level_inv;
    *scale = level_scale;
  } else {
    const Vec2 sq = Load(sqs + i);
    *inv = 1.0 / (m.sp + sq);
    *scale = m.two_pi_sp * sq * *inv;
  }
}

// Minus the (clamped) exponent of every lane of a span, into exps. level_inv is 1 / s
// for a uniform level.
template <bool kUniform>
double* SpanExponents(const GaussianGrid& grid, const Span& span, const LinearModel& m,
                      Vec2 level_inv, double* exps) {
  // -0.5 (du^2 + dv^2) / s rounds as its negation: halving and negation are exact.
  const Vec2 minus_half_inv = -0.5 * level_inv;
  // In locals: the stores to exps could alias them.
  const double* const x = grid.x();
  const double* const y = grid.y();
  const double* const sqs = grid.sigma_squared();
  const int end = span.end;
  int i = span.begin;
#if HANDLOOP_SIMD_AVX2
  for (; kUniform && i + 3 < end; i += 4, exps += 4) {  // the loop below, four lanes a step
    const Vec4 du = Wide(m.u) - Load4(x + i), dv = Wide(m.v) - Load4(y + i);
    Store4(exps, Max((du * du + dv * dv) * Wide(minus_half_inv), Broadcast4(-kMaxExponent)));
  }
#endif
  for (; i < end; i += 2, exps += 2) {
    const Vec2 du = m.u - Load(x + i), dv = m.v - Load(y + i);
    Vec2 minus_exponent;
    if constexpr (kUniform) {
      minus_exponent = (du * du + dv * dv) * minus_half_inv;
    } else {
      const Vec2 inv = 1.0 / (m.sp + Load(sqs + i));
      minus_exponent = -(0.5 * (du * du + dv * dv) * inv);
    }
    Store(exps, Max(minus_exponent, Broadcast(-kMaxExponent)));
  }
  return exps;
}

// Running sums of the vectorized loops (PairSums per lane).
struct LinearSums {
  Vec2 value{}, du{}, dv{}, inv{}, exponent_inv{}, depth{};
  Mask2 pairs{};
};

// Items i and i + 1 of a span, branch-free: lanes outside the depth support, the
// cutoff or the label are masked to zero, and so is the second lane when kLast (a span
// of odd length; the mask is a constant, as SSE2 has no 64-bit integer compare).
template <bool kGradient, bool kUniform, Exclusive kMode, bool kLast>
inline void PairStep(const GaussianGrid& grid, int i, const LinearModel& m, Vec2 level_inv,
                     Vec2 level_scale, const double* exps, LinearSums* s, double* explained,
                     const double* slope) {
  Vec2 inv, scale;
  InverseAndScale<kUniform>(m, grid.sigma_squared(), i, level_inv, level_scale, &inv, &scale);
  const Vec2 du = m.u - Load(grid.x() + i), dv = m.v - Load(grid.y() + i);
  const Vec2 exponent = 0.5 * (du * du + dv * dv) * inv;
  const Vec2 difference = m.model_depth - Load(grid.depth() + i);
  const Vec2 distance = Abs(difference);
  const Mask2 label_ok = Equal(Load(grid.label() + i), m.model_label) | m.any_label;
  // Counted as the per-pair path counts: within the depth support and the cutoff,
  // whatever the labels.
  Mask2 counted_pair = Less(distance, m.support) & LessEqual(exponent, m.cutoff);
  if constexpr (kLast) counted_pair &= Mask2{-1, 0};
  const Mask2 ok = counted_pair & label_ok;
  Vec2 overlap = scale * Load(exps);
  if constexpr (kMode == Exclusive::kWeighted) overlap *= Load(slope + i);
  const Vec2 weighted = Select(ok, (1.0 - distance * m.inv_support) * overlap);
  if constexpr (kMode == Exclusive::kScatter) Store(explained + i, Load(explained + i) + weighted);
  s->value += weighted;
  s->pairs += counted_pair;
  if constexpr (kGradient) {
    const Vec2 weighted_inv = weighted * inv;
    s->du += weighted_inv * du;
    s->dv += weighted_inv * dv;
    s->inv += weighted_inv;
    s->exponent_inv += weighted_inv * Min(exponent, Broadcast(kMaxExponent));
    const Vec2 counted = Select(ok, overlap);
    s->depth +=
        Select(Less(difference, Vec2{}), counted) - Select(Less(Vec2{}, difference), counted);
  }
}

// The pairs of a span, two per step; exps as SpanExponents stored them.
template <bool kGradient, bool kUniform, Exclusive kMode>
const double* SpanPairs(const GaussianGrid& grid, const Span& span, const LinearModel& m,
                        Vec2 level_inv, Vec2 level_scale, const double* exps, LinearSums* sums,
                        double* explained, const double* slope) {
  LinearSums s = *sums;  // in locals: through the pointer they would alias the arrays
  int i = span.begin;
  for (; i + 1 < span.end; i += 2, exps += 2) {
    PairStep<kGradient, kUniform, kMode, false>(grid, i, m, level_inv, level_scale, exps, &s,
                                                explained, slope);
  }
  if (i < span.end) {
    PairStep<kGradient, kUniform, kMode, true>(grid, i, m, level_inv, level_scale, exps, &s,
                                               explained, slope);
    exps += 2;
  }
  *sums = s;
  return exps;
}

// The options of the loop over a uniform level's pairs.
struct UniformLoop {
  static constexpr int kGradient = 1, kLabels = 2, kClamp = 4;  // bits of a template mask
};

// A uniform level's sums before its constants 1 / s and scale: with x the pair's
// f exp(-e) (times the slope when weighted), value = sum x, du = sum x du, dv likewise,
// exponent = sum x e and depth = sum over counted pairs of -sign(d_p - d_q) exp(-e).
// Its pairs then need neither constant.
struct UniformSums {
  Vec2 value{}, du{}, dv{}, exponent{}, depth{};
  Mask2 pairs{};
};

// A lattice level's tables, for the pair loops.
struct LatticeTables {
  const double* columns;
  const double* rows;
  int first_column, first_row;
};

// Items i and i + 1 of a span of a uniform level, as PairStep; the options are
// UniformLoop bits: the gradient sums, the label test, the exponent's clamp (needed
// only when the cutoff is above it). kTables: the exps from the lattice tables t,
// else from exps.
template <int kOptions, Exclusive kMode, bool kTables, bool kLast>
inline void UniformPairStep(const GaussianGrid& grid, int i, const LinearModel& m, Vec2 half_inv,
                            Vec2 scale, const double* exps, const LatticeTables& t, UniformSums* s,
                            double* explained, const double* slope) {
  const Vec2 du = m.u - Load(grid.x() + i), dv = m.v - Load(grid.y() + i);
  // 0.5 (du^2 + dv^2) / s as the other loops round it: halving is exact.
  const Vec2 exponent = (du * du + dv * dv) * half_inv;
  const Vec2 difference = m.model_depth - Load(grid.depth() + i);
  const Vec2 distance = Abs(difference);
  Mask2 counted_pair = Less(distance, m.support) & LessEqual(exponent, m.cutoff);
  if constexpr (kLast) counted_pair &= Mask2{-1, 0};
  Mask2 ok = counted_pair;
  if constexpr ((kOptions & UniformLoop::kLabels) != 0) {
    ok &= Equal(Load(grid.label() + i), m.model_label);
  }
  Vec2 overlap;
  if constexpr (kTables) {
    const int j = kLast ? i : i + 1;  // a lane past the span reads item i again
    const int* column = grid.column();
    const int* row = grid.row();
    // Offsets from the tables' first entries are >= 0: unsigned, they index without a
    // sign extension.
    const auto at = [](const double* table, int index, int first) {
      return table[static_cast<unsigned>(index - first)];
    };
    const Vec2 ex{at(t.columns, column[i], t.first_column),
                  at(t.columns, column[j], t.first_column)};
    const Vec2 ey{at(t.rows, row[i], t.first_row), at(t.rows, row[j], t.first_row)};
    overlap = ex * ey;
  } else {
    overlap = Load(exps);
  }
  if constexpr (kMode == Exclusive::kWeighted) overlap *= Load(slope + i);
  const Vec2 weighted = Select(ok, (1.0 - distance * m.inv_support) * overlap);
  if constexpr (kMode == Exclusive::kScatter) {
    Store(explained + i, Load(explained + i) + scale * weighted);
  }
  s->value += weighted;
  s->pairs += counted_pair;
  if constexpr ((kOptions & UniformLoop::kGradient) != 0) {
    s->du += weighted * du;
    s->dv += weighted * dv;
    if constexpr ((kOptions & UniformLoop::kClamp) != 0) {
      s->exponent += weighted * Min(exponent, Broadcast(kMaxExponent));
    } else {
      s->exponent += weighted * exponent;
    }
    const Vec2 counted = Select(ok, overlap);
    s->depth +=
        Select(Less(difference, Vec2{}), counted) - Select(Less(Vec2{}, difference), counted);
  }
}

#if HANDLOOP_SIMD_AVX2
// Items i .. i + 3 of a span of a uniform level, in the AVX2 build: UniformPairStep's
// operations on four lanes, then the halves added to the sums as its two steps (items
// i, i + 1, then i + 2, i + 3) add them, so the sums have the baseline's bits.
template <int kOptions, Exclusive kMode, bool kTables>
inline void UniformPairStep4(const GaussianGrid& grid, int i, const LinearModel& m, Vec2 half_inv,
                             Vec2 scale, const double* exps, const LatticeTables& t, UniformSums* s,
                             double* explained, const double* slope) {
  const Vec4 du = Wide(m.u) - Load4(grid.x() + i), dv = Wide(m.v) - Load4(grid.y() + i);
  const Vec4 exponent = (du * du + dv * dv) * Wide(half_inv);
  const Vec4 difference = Wide(m.model_depth) - Load4(grid.depth() + i);
  const Vec4 distance = Abs(difference);
  const Mask4 counted_pair = Less(distance, Wide(m.support)) & LessEqual(exponent, Wide(m.cutoff));
  Mask4 ok = counted_pair;
  if constexpr ((kOptions & UniformLoop::kLabels) != 0) {
    ok &= Equal(Load4(grid.label() + i), Wide(m.model_label));
  }
  Vec4 overlap;
  if constexpr (kTables) {
    const int* column = grid.column() + i;
    const int* row = grid.row() + i;
    const auto at = [](const double* table, int index, int first) {
      return table[static_cast<unsigned>(index - first)];
    };
    const Vec4 ex{
        at(t.columns, column[0], t.first_column), at(t.columns, column[1], t.first_column),
        at(t.columns, column[2], t.first_column), at(t.columns, column[3], t.first_column)};
    const Vec4 ey{at(t.rows, row[0], t.first_row), at(t.rows, row[1], t.first_row),
                  at(t.rows, row[2], t.first_row), at(t.rows, row[3], t.first_row)};
    overlap = ex * ey;
  } else {
    overlap = Load4(exps);
  }
  if constexpr (kMode == Exclusive::kWeighted) overlap *= Load4(slope + i);
  const Vec4 weighted = Select(ok, (1.0 - distance * Wide(m.inv_support)) * overlap);
  if constexpr (kMode == Exclusive::kScatter) {
    Store4(explained + i, Load4(explained + i) + Wide(scale) * weighted);
  }
  const auto add = [](Vec2* sum, Vec4 lanes) {
    *sum += Low(lanes);
    *sum += High(lanes);
  };
  add(&s->value, weighted);
  s->pairs += Low(counted_pair);
  s->pairs += High(counted_pair);
  if constexpr ((kOptions & UniformLoop::kGradient) != 0) {
    add(&s->du, weighted * du);
    add(&s->dv, weighted * dv);
    if constexpr ((kOptions & UniformLoop::kClamp) != 0) {
      add(&s->exponent, weighted * Min(exponent, Broadcast4(kMaxExponent)));
    } else {
      add(&s->exponent, weighted * exponent);
    }
    const Vec4 counted = Select(ok, overlap);
    add(&s->depth,
        Select(Less(difference, Vec4{}), counted) - Select(Less(Vec4{}, difference), counted));
  }
}
#endif

template <int kOptions, Exclusive kMode, bool kTables>
const double* UniformSpanPairs(const GaussianGrid& grid, const Span& span, const LinearModel& m,
                               Vec2 half_inv, Vec2 scale, const double* exps,
                               const LatticeTables& t, UniformSums* sums, double* explained,
                               const double* slope) {
  UniformSums s = *sums;
  // With tables there are no exps: exps is null and stays so (no offset on a null
  // pointer).
  constexpr int kExpsPerStep = kTables ? 0 : 2;
  int i = span.begin;
#if HANDLOOP_SIMD_AVX2
  for (; i + 3 < span.end; i += 4, exps += 2 * kExpsPerStep) {
    UniformPairStep4<kOptions, kMode, kTables>(grid, i, m, half_inv, scale, exps, t, &s, explained,
                                               slope);
  }
#endif
  for (; i + 1 < span.end; i += 2, exps += kExpsPerStep) {
    UniformPairStep<kOptions, kMode, kTables, false>(grid, i, m, half_inv, scale, exps, t, &s,
                                                     explained, slope);
  }
  if (i < span.end) {
    UniformPairStep<kOptions, kMode, kTables, true>(grid, i, m, half_inv, scale, exps, t, &s,
                                                    explained, slope);
    exps += kExpsPerStep;
  }
  *sums = s;
  return exps;
}

}  // namespace
}  // namespace handloop::tracker::internal::HANDLOOP_SIMD_TARGET

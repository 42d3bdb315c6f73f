#include "tracker/internal/similarity_pairs.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "tracker/gaussian_overlap.h"
#include "tracker/internal/gaussian_row.h"
#include "tracker/internal/simd_target.h"
#include "tracker/internal/vec2.h"
#if HANDLOOP_SIMD_AVX2
#include "tracker/internal/vec4.h"
#endif

// Compiled once per instruction set (simd_target.h).
namespace handloop::tracker::internal::HANDLOOP_SIMD_TARGET {
namespace {

// Slack on the reach so rounding never culls a pair the exponent test keeps.
constexpr double kReachSlack = 1.0 + 1e-9;

// A lattice level takes tables when their entries are at most this many per candidate
// pair: by instruction counts on BM_TrackDepthOnly 5 is best (2: 5% more, always: 3%).
constexpr double kTableEntriesPerCandidate = 5.0;

// Grows v to at least n entries, on the rare call that needs it.
template <typename T>
inline void Reserve(std::vector<T>* v, size_t n) {
  if (v->size() < n) ResizeWorkspace(v, 2 * n + 64);
}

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

// Items i and i + 1 of a span of a uniform level, as PairStep; the options are
// UniformLoop bits: the gradient sums, the label test, the exponent's clamp (needed
// only when the cutoff is above it).
// A lattice level's tables, for the pair loops.
struct LatticeTables {
  const double* columns;
  const double* rows;
  int first_column, first_row;
};

// kTables: the exps from the lattice tables t, else from exps.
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

// Adds a uniform level's sums, times its constants, to the running sums.
void FoldUniform(const UniformSums& level, const LevelQuery& q, LinearSums* sums) {
  const Vec2 scale = Broadcast(q.scale), scale_inv = Broadcast(q.scale * q.inv);
  sums->value += scale * level.value;
  sums->pairs += level.pairs;
  sums->du += scale_inv * level.du;
  sums->dv += scale_inv * level.dv;
  sums->inv += scale_inv * level.value;
  sums->exponent_inv += scale_inv * level.exponent;
  sums->depth += scale * level.depth;
}

template <int kOptions, Exclusive kMode>
PairSums SumLinearT(const GaussianGrid& grid, const LinearModel& m, double support,
                    const Workspace& w, const Prepared& at, double* explained,
                    const double* slope) {
  constexpr bool kGradient = (kOptions & UniformLoop::kGradient) != 0;
  const std::vector<GaussianGrid::Level>& levels = grid.levels();
  LinearSums sums;
  UniformSums uniform;
  const LevelQuery* uniform_level = nullptr;  // whose pairs `uniform` holds
  const double* next = w.exps.data() + at.exp_begin;
  for (size_t k = at.span_begin; k < at.span_end; ++k) {
    const Span& span = w.spans[k];
    const LevelQuery& q = w.levels[at.level_begin + span.level];
    if (levels[span.level].uniform) {
      if (&q != uniform_level) {
        if (uniform_level) FoldUniform(uniform, *uniform_level, &sums);
        uniform = UniformSums();
        uniform_level = &q;
      }
      const Vec2 half_inv = Broadcast(0.5 * q.inv), scale = Broadcast(q.scale);
      if (q.tables) {
        const LatticeTables t{w.tables.data() + q.columns, w.tables.data() + q.rows, q.first_column,
                              q.first_row};
        UniformSpanPairs<kOptions, kMode, true>(grid, span, m, half_inv, scale, nullptr, t,
                                                &uniform, explained, slope);
      } else {
        next = UniformSpanPairs<kOptions, kMode, false>(grid, span, m, half_inv, scale, next, {},
                                                        &uniform, explained, slope);
      }
    } else {
      next = SpanPairs<kGradient, false, kMode>(grid, span, m, Broadcast(q.inv), Broadcast(q.scale),
                                                next, &sums, explained, slope);
    }
  }
  if (uniform_level) FoldUniform(uniform, *uniform_level, &sums);
  PairSums result;
  result.value = Sum(sums.value);
  result.pairs = CountSet(sums.pairs);
  if constexpr (kGradient) {
    result.du = Sum(sums.du);
    result.dv = Sum(sums.dv);
    result.inv = Sum(sums.inv);
    result.exponent_inv = Sum(sums.exponent_inv);
    result.depth = Sum(sums.depth) / support;
  }
  return result;
}

template <int kOptions>
PairSums SumLinearMode(Exclusive mode, const GaussianGrid& grid, const LinearModel& m,
                       double support, const Workspace& w, const Prepared& at, double* explained,
                       const double* slope) {
  switch (mode) {
    case Exclusive::kScatter:
      return SumLinearT<kOptions, Exclusive::kScatter>(grid, m, support, w, at, explained, slope);
    case Exclusive::kWeighted:
      return SumLinearT<kOptions, Exclusive::kWeighted>(grid, m, support, w, at, explained, slope);
    case Exclusive::kOff:
      break;
  }
  return SumLinearT<kOptions, Exclusive::kOff>(grid, m, support, w, at, explained, slope);
}

// The loop's options as template bits, from the runtime ones.
template <int kOptions = 0, int kBit = 1>
PairSums SumLinearOptions(int options, Exclusive mode, const GaussianGrid& grid,
                          const LinearModel& m, double support, const Workspace& w,
                          const Prepared& at, double* explained, const double* slope) {
  if constexpr (kBit > UniformLoop::kClamp) {
    return SumLinearMode<kOptions>(mode, grid, m, support, w, at, explained, slope);
  } else {
    return (options & kBit) != 0 ? SumLinearOptions<kOptions | kBit, 2 * kBit>(
                                       options, mode, grid, m, support, w, at, explained, slope)
                                 : SumLinearOptions<kOptions, 2 * kBit>(
                                       options, mode, grid, m, support, w, at, explained, slope);
  }
}

}  // namespace

void PrepareLinear(const GaussianGrid& grid, double cutoff, const Projected& p, bool tables,
                   Workspace* w, Prepared* at, size_t level_end, int first_item) {
  const std::vector<GaussianGrid::Level>& levels = grid.levels();
  size_t spans = at->span_begin;
  if (w->levels.size() < at->level_begin + levels.size()) {
    ResizeWorkspace(&w->levels, at->level_begin + levels.size());
  }
  LevelQuery* const queries = w->levels.data() + at->level_begin;
  LinearModel m;  // only the centre and sigma^2 are used
  m.u = Broadcast(p.u);
  m.v = Broadcast(p.v);
  m.sp = Broadcast(p.sp);
  size_t lanes = 0, table = at->table_begin;
  level_end = std::min(level_end, levels.size());
  for (size_t l = 0; l < level_end; ++l) {
    const GaussianGrid::Level& level = levels[l];
    LevelQuery& q = queries[l];
    const double sq = level.max_sigma_squared;
    q.inv = 1.0 / (p.sp + sq);
    q.scale = 2.0 * M_PI * p.sp * sq * q.inv;
    const double reach = std::sqrt(2.0 * (p.sp + sq) * cutoff) * kReachSlack;
    const Vec2 inv = Broadcast(q.inv);
    // Room for the level at once, so the span loop needs no checks: a span per cell row
    // at most, and its items' lanes plus one.
    Reserve(&w->spans, spans + level.rows);
    Reserve(&w->exps, at->exp_begin + lanes + (level.end - level.begin) + level.rows);
    Span* const span_data = w->spans.data();
    const auto exponents = [&](const Span& span) {
      const size_t span_lanes = static_cast<size_t>(span.end - span.begin + 1) & ~size_t{1};
      double* const exps = w->exps.data() + at->exp_begin + lanes;
      if (level.uniform) {
        SpanExponents<true>(grid, span, m, inv, exps);
      } else {
        SpanExponents<false>(grid, span, m, inv, exps);
      }
      lanes += span_lanes;
    };
    const bool lattice = tables && level.lattice;
    const size_t first_span = spans;
    size_t candidates = 0;
    grid.ForEachSpan(level, p.u, p.v, reach, [&](int begin, int end) {
      if (l + 1 == level_end) begin = std::max(begin, first_item);
      if (begin >= end) return;
      const Span span{begin, end, static_cast<int>(l)};
      candidates += static_cast<size_t>(end - begin);
      // The exponents at once, while the span is at hand.
      if (!lattice) exponents(span);
      // A span starting where the last one, of even length, ends joins it: its items keep
      // their lanes and order in each lane's sums (rows meet where cells between are empty).
      if (spans > first_span) {
        Span& last = span_data[spans - 1];
        if (last.end == begin && ((last.end - last.begin) & 1) == 0) {
          last.end = end;
          return;
        }
      }
      span_data[spans++] = span;
    });
    // Tables where their entries (about 2 reach / step per axis) cost less than the
    // candidates' exps.
    const double entries =
        2.0 * (std::min(2.0 * reach * level.inv_step, 1.0 * level.lattice_columns) +
               std::min(2.0 * reach * level.inv_step, 1.0 * level.lattice_rows)) +
        kGaussianRowPadding;
    q.tables = lattice && candidates > 0 && entries <= kTableEntriesPerCandidate * candidates;
    if (!q.tables) {
      if (lattice) {
        for (size_t k = first_span; k < spans; ++k) exponents(w->spans[k]);
      }
      continue;
    }
    // The lattice columns and rows of every cell the spans cover: a cell reaches at
    // most a cell past the disc (and a step more for rounding).
    const double margin = reach + level.cell + level.step;
    const auto first_index = [&](double centre, double origin, int count) {
      const double index = std::floor((centre - margin - origin) * level.inv_step);
      return static_cast<int>(std::min(std::max(index, 0.0), count - 1.0));
    };
    const auto last_index = [&](double centre, double origin, int count) {
      const double index = std::ceil((centre + margin - origin) * level.inv_step);
      return static_cast<int>(std::min(std::max(index, 0.0), count - 1.0));
    };
    q.first_column = first_index(p.u, level.x0, level.lattice_columns);
    q.first_row = first_index(p.v, level.y0, level.lattice_rows);
    const int columns = last_index(p.u, level.x0, level.lattice_columns) - q.first_column + 1;
    const int rows = last_index(p.v, level.y0, level.lattice_rows) - q.first_row + 1;
    q.columns = table;
    q.rows = table + columns + kGaussianRowPadding;
    table = q.rows + rows + kGaussianRowPadding;
    if (w->tables.size() < table) ResizeWorkspace(&w->tables, 2 * table + 256);
    FillGaussianRow(p.u, level.x0, level.step, q.first_column, columns, 0.5 * q.inv, reach,
                    w->tables.data() + q.columns);
    FillGaussianRow(p.v, level.y0, level.step, q.first_row, rows, 0.5 * q.inv, reach,
                    w->tables.data() + q.rows);
  }
  at->span_end = spans;
  at->exp_end = at->exp_begin + lanes;
  at->table_end = table;
  double* const exps = w->exps.data();
  const size_t exp_end = at->exp_end;
  size_t k = at->exp_begin;
#if HANDLOOP_SIMD_AVX2
  for (; k + 3 < exp_end; k += 4) Store4(exps + k, ExpNonPositive(Load4(exps + k)));
#endif
  for (; k < exp_end; k += 2) Store(exps + k, ExpNonPositive(Load(exps + k)));
}

PairSums SumLinear(const GaussianGrid& grid, double cutoff, const Projected& p,
                   const SimilarityFactor::LinearDepthForm& form, double label, bool gradient,
                   Exclusive mode, const Workspace& w, const Prepared& at, double* explained,
                   const double* slope) {
  const LinearModel m = MakeLinearModel(cutoff, p, form, label);
  const int options = (gradient ? UniformLoop::kGradient : 0) |
                      (form.match_labels ? UniformLoop::kLabels : 0) |
                      (cutoff > kMaxExponent ? UniformLoop::kClamp : 0);
  return SumLinearOptions(options, mode, grid, m, form.support, w, at, explained, slope);
}

double ImageSelfOverlap(const GaussianGrid& grid, double cutoff, int a, double* r) {
  const double sa = grid.sigma_squared()[a];
  const Projected p{grid.x()[a], grid.y()[a], sa, 0.0};
  LinearModel m;  // only the centre and sigma^2 are used
  m.u = Broadcast(p.u);
  m.v = Broadcast(p.v);
  m.sp = Broadcast(sa);
  m.two_pi_sp = Broadcast(2.0 * M_PI * sa);
  Workspace& w = ThreadWorkspace();
  const std::vector<GaussianGrid::Level>& levels = grid.levels();
  Prepared at;
  // No tables: each item's pairs are too few to pay for them.
  HANDLOOP_SIMD_TARGET::PrepareLinear(grid, cutoff, p, false, &w, &at, grid.level_of(a) + 1, a + 1);
  Vec2 sum{};
  const double* next = w.exps.data();
  for (size_t k = at.span_begin; k < at.span_end; ++k) {
    const Span& span = w.spans[k];
    const LevelQuery& q = w.levels[span.level];
    const bool uniform = levels[span.level].uniform;
    const Vec2 level_inv = Broadcast(q.inv), level_scale = Broadcast(q.scale);
    for (int i = span.begin; i < span.end; i += 2, next += 2) {
      const Mask2 in_span = i + 1 < span.end ? Mask2{-1, -1} : Mask2{-1, 0};
      Vec2 inv, scale;
      if (uniform) {
        InverseAndScale<true>(m, grid.sigma_squared(), i, level_inv, level_scale, &inv, &scale);
      } else {
        InverseAndScale<false>(m, grid.sigma_squared(), i, level_inv, level_scale, &inv, &scale);
      }
      const Vec2 du = m.u - Load(grid.x() + i), dv = m.v - Load(grid.y() + i);
      const Vec2 exponent = 0.5 * (du * du + dv * dv) * inv;
      const Mask2 ok = in_span & LessEqual(exponent, Broadcast(cutoff));
      const Vec2 overlap = Select(ok, scale * Load(next));
      sum += overlap;
      if (r) Store(r + i, Load(r + i) + overlap);
    }
  }
  if (r) r[a] += Overlap2d(sa, sa, 0.0) + Sum(sum);
  return Overlap2d(sa, sa, 0.0) + 2.0 * Sum(sum);
}

}  // namespace handloop::tracker::internal::HANDLOOP_SIMD_TARGET

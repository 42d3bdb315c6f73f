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

// The per-span kernels, in a fragment of this file (read it for what it says).
#define HANDLOOP_TRACKER_INTERNAL_SIMILARITY_PAIRS_CC_
#include "tracker/internal/similarity_pair_steps.inc"
#undef HANDLOOP_TRACKER_INTERNAL_SIMILARITY_PAIRS_CC_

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

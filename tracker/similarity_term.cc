#include "tracker/similarity_term.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "tracker/gaussian_overlap.h"
#include "tracker/internal/gaussian_grid.h"
#include "tracker/internal/vec2.h"

namespace handloop::tracker {
namespace {

using internal::GaussianGrid;
using internal::Mask2;
using internal::Vec2;

// Exponents are clamped here before exp: beyond it a pair adds < 1e-304 of a full
// overlap (only reached with an infinite cutoff), and no lane overflows.
constexpr double kMaxExponent = 700.0;

// Slack on the reach so rounding never culls a pair the exponent test keeps.
constexpr double kReachSlack = 1.0 + 1e-9;

// A model Gaussian as projected (paper section 3.2).
struct Projected {
  double u, v;         // centre, pixels
  double sp;           // sigma_p^2, pixels^2
  double model_depth;  // d_p = z - sigma_h
};

// Sums over one model Gaussian's pairs, f the factor and D the overlap:
// value = sum f D, du = sum f D du / s, dv likewise, inv = sum f D / s,
// exponent_inv = sum f D e / s (s = s_p^2 + s_q^2, e the exponent) and
// depth = sum (d f / d d_p) D: the gradient follows from these.
struct PairSums {
  double value = 0.0, du = 0.0, dv = 0.0, inv = 0.0, exponent_inv = 0.0, depth = 0.0;
  std::int64_t pairs = 0;
};

// A run of one level's image Gaussians near a model Gaussian.
struct Span {
  int begin, end, level;
};

// Per-thread buffers of the pair loops, reused across calls: no allocation per
// evaluation once grown, and Evaluate stays const and thread-safe.
struct Workspace {
  std::vector<Span> spans;
  std::vector<double> exps;  // per lane: minus the exponent, then its exp
  std::vector<double> level_inv, level_scale;
};

Workspace& ThreadWorkspace() {
  thread_local Workspace workspace;
  return workspace;
}

// Stores span number *count, growing the buffer on the rare call that needs it; the
// spans are w->spans[0, *count).
inline void AddSpan(Workspace* w, size_t* count, const Span& span) {
  if (*count == w->spans.size()) w->spans.resize(2 * *count + 64);
  w->spans[(*count)++] = span;
}

// One model Gaussian's constants for the vectorized loops.
struct LinearModel {
  Vec2 u, v, sp, model_depth, two_pi_sp, support, inv_support, model_label;
  Mask2 any_label;
  double cutoff;
};

// 1 / s and the overlap's scale 2 pi s_p^2 s_q^2 / s of two lanes: per level when every
// image sigma of the level is the same (kUniform), else per lane.
template <bool kUniform>
void InverseAndScale(const LinearModel& m, const double* sqs, int i, Vec2 level_inv,
                     Vec2 level_scale, Vec2* inv, Vec2* scale) {
  if constexpr (kUniform) {
    *inv = level_inv;
    *scale = level_scale;
  } else {
    const Vec2 sq = internal::Load(sqs + i);
    *inv = 1.0 / (m.sp + sq);
    *scale = m.two_pi_sp * sq * *inv;
  }
}

// Pass 1: minus the (clamped) exponent of every lane of a span, into exps.
template <bool kUniform>
double* SpanExponents(const GaussianGrid& grid, const Span& span, const LinearModel& m,
                      Vec2 level_inv, double* exps) {
  for (int i = span.begin; i < span.end; i += 2, exps += 2) {
    Vec2 inv, scale;
    InverseAndScale<kUniform>(m, grid.sigma_squared(), i, level_inv, Vec2{}, &inv, &scale);
    const Vec2 du = m.u - internal::Load(grid.x() + i), dv = m.v - internal::Load(grid.y() + i);
    const Vec2 exponent = 0.5 * (du * du + dv * dv) * inv;
    const Vec2 negated = -internal::Min(exponent, internal::Broadcast(kMaxExponent));
    std::memcpy(exps, &negated, sizeof(negated));
  }
  return exps;
}

// Running sums of the vectorized loops (PairSums per lane).
struct LinearSums {
  Vec2 value{}, du{}, dv{}, inv{}, exponent_inv{}, depth{};
  Mask2 pairs{};
};

// Pass 3: the pairs of a span, two per step, branch-free: lanes outside the span, the
// depth support, the cutoff or the label are masked to zero.
template <bool kGradient, bool kUniform>
const double* SpanPairs(const GaussianGrid& grid, const Span& span, const LinearModel& m,
                        Vec2 level_inv, Vec2 level_scale, const double* exps, LinearSums* sums) {
  LinearSums s = *sums;  // in locals: through the pointer they would alias the arrays
  for (int i = span.begin; i < span.end; i += 2, exps += 2) {
    const Mask2 in_span = Mask2{i, i + 1} < span.end;
    Vec2 inv, scale;
    InverseAndScale<kUniform>(m, grid.sigma_squared(), i, level_inv, level_scale, &inv, &scale);
    const Vec2 du = m.u - internal::Load(grid.x() + i), dv = m.v - internal::Load(grid.y() + i);
    const Vec2 exponent = 0.5 * (du * du + dv * dv) * inv;
    const Vec2 difference = m.model_depth - internal::Load(grid.depth() + i);
    const Vec2 distance = internal::Abs(difference);
    const Mask2 label_ok = (internal::Load(grid.label() + i) == m.model_label) | m.any_label;
    // Counted as the per-pair path counts: within the depth support and the cutoff,
    // whatever the labels.
    const Mask2 counted_pair = in_span & (distance < m.support) & (exponent <= m.cutoff);
    const Mask2 ok = counted_pair & label_ok;
    const Vec2 overlap = scale * internal::Load(exps);
    const Vec2 weighted = internal::Select(ok, (1.0 - distance * m.inv_support) * overlap);
    s.value += weighted;
    s.pairs += counted_pair;
    if constexpr (kGradient) {
      const Vec2 weighted_inv = weighted * inv;
      s.du += weighted_inv * du;
      s.dv += weighted_inv * dv;
      s.inv += weighted_inv;
      s.exponent_inv += weighted_inv * internal::Min(exponent, internal::Broadcast(kMaxExponent));
      const Vec2 counted = internal::Select(ok, overlap);
      s.depth +=
          internal::Select(difference < 0.0, counted) - internal::Select(difference > 0.0, counted);
    }
  }
  *sums = s;
  return exps;
}

// The pairs of one model Gaussian under a SimilarityFactor::LinearDepthForm. Three
// passes over its spans (exponents, exps, sums), so the exps run as one loop of
// independent lanes rather than a long dependency chain inside the pair loop.
template <bool kGradient>
PairSums LinearFactorPairs(const GaussianGrid& grid, double cutoff, const Projected& p,
                           const SimilarityFactor::LinearDepthForm& form, double label) {
  LinearModel m;
  m.u = internal::Broadcast(p.u);
  m.v = internal::Broadcast(p.v);
  m.sp = internal::Broadcast(p.sp);
  m.model_depth = internal::Broadcast(p.model_depth);
  m.two_pi_sp = internal::Broadcast(2.0 * M_PI * p.sp);
  m.support = internal::Broadcast(form.support);
  m.inv_support = internal::Broadcast(1.0 / form.support);
  m.model_label = internal::Broadcast(label);
  m.any_label = form.match_labels ? Mask2{0, 0} : Mask2{-1, -1};
  m.cutoff = cutoff;

  Workspace& w = ThreadWorkspace();
  const std::vector<GaussianGrid::Level>& levels = grid.levels();
  size_t spans = 0;
  w.level_inv.resize(levels.size());
  w.level_scale.resize(levels.size());
  size_t lanes = 0;
  for (size_t l = 0; l < levels.size(); ++l) {
    const double sq = levels[l].max_sigma_squared;
    w.level_inv[l] = 1.0 / (p.sp + sq);
    w.level_scale[l] = 2.0 * M_PI * p.sp * sq * w.level_inv[l];
    const double reach = std::sqrt(2.0 * (p.sp + sq) * cutoff) * kReachSlack;
    grid.ForEachSpan(levels[l], p.u, p.v, reach, [&](int begin, int end) {
      AddSpan(&w, &spans, {begin, end, static_cast<int>(l)});
      lanes += static_cast<size_t>(end - begin + 1) & ~size_t{1};
    });
  }
  const Span* const spans_end = w.spans.data() + spans;
  if (w.exps.size() < lanes) w.exps.resize(lanes);

  double* exps = w.exps.data();
  for (const Span* it = w.spans.data(); it != spans_end; ++it) {
    const Span& span = *it;
    const Vec2 inv = internal::Broadcast(w.level_inv[span.level]);
    exps = levels[span.level].uniform ? SpanExponents<true>(grid, span, m, inv, exps)
                                      : SpanExponents<false>(grid, span, m, inv, exps);
  }
  for (size_t k = 0; k < lanes; k += 2) {
    const Vec2 e = internal::ExpNonPositive(internal::Load(w.exps.data() + k));
    std::memcpy(w.exps.data() + k, &e, sizeof(e));
  }
  LinearSums sums;
  const double* next = w.exps.data();
  for (const Span* it = w.spans.data(); it != spans_end; ++it) {
    const Span& span = *it;
    const Vec2 inv = internal::Broadcast(w.level_inv[span.level]);
    const Vec2 scale = internal::Broadcast(w.level_scale[span.level]);
    next = levels[span.level].uniform
               ? SpanPairs<kGradient, true>(grid, span, m, inv, scale, next, &sums)
               : SpanPairs<kGradient, false>(grid, span, m, inv, scale, next, &sums);
  }

  PairSums result;
  result.value = internal::Sum(sums.value);
  result.pairs = internal::CountSet(sums.pairs);
  if constexpr (kGradient) {
    result.du = internal::Sum(sums.du);
    result.dv = internal::Sum(sums.dv);
    result.inv = internal::Sum(sums.inv);
    result.exponent_inv = internal::Sum(sums.exponent_inv);
    result.depth = internal::Sum(sums.depth) / form.support;
  }
  return result;
}

// The same for any factor: one virtual call per pair within its depth support.
PairSums GenericFactorPairs(const GaussianGrid& grid, double cutoff, const Projected& p,
                            const SimilarityFactor& factor, const PosedGaussian& model,
                            const std::vector<ImageGaussian>& image, bool gradient) {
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
      const double overlap = 2.0 * M_PI * p.sp * sq * inv * std::exp(-exponent);
      const double weighted = f * overlap;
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

// E(C_I, C_I) of item `a` with itself and with every later item (times 2: both
// orders), later items being at its own level or above. Passes as LinearFactorPairs'.
double ImageSelfOverlap(const GaussianGrid& grid, double cutoff, int a) {
  const double sa = grid.sigma_squared()[a];
  LinearModel m;  // only the centre and sigma^2 are used
  m.u = internal::Broadcast(grid.x()[a]);
  m.v = internal::Broadcast(grid.y()[a]);
  m.sp = internal::Broadcast(sa);
  m.two_pi_sp = internal::Broadcast(2.0 * M_PI * sa);
  Workspace& w = ThreadWorkspace();
  const std::vector<GaussianGrid::Level>& levels = grid.levels();
  size_t spans = 0;
  w.level_inv.resize(levels.size());
  w.level_scale.resize(levels.size());
  size_t lanes = 0;
  for (size_t l = grid.level_of(a); l < levels.size(); ++l) {
    const double sq = levels[l].max_sigma_squared;
    w.level_inv[l] = 1.0 / (sa + sq);
    w.level_scale[l] = 2.0 * M_PI * sa * sq * w.level_inv[l];
    const double reach = std::sqrt(2.0 * (sa + sq) * cutoff) * kReachSlack;
    grid.ForEachSpan(levels[l], grid.x()[a], grid.y()[a], reach, [&](int begin, int end) {
      begin = std::max(begin, a + 1);
      if (begin >= end) return;
      AddSpan(&w, &spans, {begin, end, static_cast<int>(l)});
      lanes += static_cast<size_t>(end - begin + 1) & ~size_t{1};
    });
  }
  const Span* const spans_end = w.spans.data() + spans;
  if (w.exps.size() < lanes) w.exps.resize(lanes);
  double* exps = w.exps.data();
  for (const Span* it = w.spans.data(); it != spans_end; ++it) {
    const Span& span = *it;
    const Vec2 inv = internal::Broadcast(w.level_inv[span.level]);
    exps = levels[span.level].uniform ? SpanExponents<true>(grid, span, m, inv, exps)
                                      : SpanExponents<false>(grid, span, m, inv, exps);
  }
  for (size_t k = 0; k < lanes; k += 2) {
    const Vec2 e = internal::ExpNonPositive(internal::Load(w.exps.data() + k));
    std::memcpy(w.exps.data() + k, &e, sizeof(e));
  }
  Vec2 sum{};
  const double* next = w.exps.data();
  for (const Span* it = w.spans.data(); it != spans_end; ++it) {
    const Span& span = *it;
    const bool uniform = levels[span.level].uniform;
    const Vec2 level_inv = internal::Broadcast(w.level_inv[span.level]);
    const Vec2 level_scale = internal::Broadcast(w.level_scale[span.level]);
    for (int i = span.begin; i < span.end; i += 2, next += 2) {
      const Mask2 in_span = Mask2{i, i + 1} < span.end;
      Vec2 inv, scale;
      if (uniform) {
        InverseAndScale<true>(m, grid.sigma_squared(), i, level_inv, level_scale, &inv, &scale);
      } else {
        InverseAndScale<false>(m, grid.sigma_squared(), i, level_inv, level_scale, &inv, &scale);
      }
      const Vec2 du = m.u - internal::Load(grid.x() + i), dv = m.v - internal::Load(grid.y() + i);
      const Vec2 exponent = 0.5 * (du * du + dv * dv) * inv;
      const Mask2 ok = in_span & (exponent <= cutoff);
      sum += internal::Select(ok, scale * internal::Load(next));
    }
  }
  return Overlap2d(sa, sa, 0.0) + 2.0 * internal::Sum(sum);
}

}  // namespace

double DepthSimilarityFactor::Factor(const PosedGaussian& model, double model_depth,
                                     const ImageGaussian& image, double* d_factor_d_depth) const {
  const double difference = model_depth - image.depth;
  const double support = 2.0 * model.sigma;
  if (std::abs(difference) >= support) {
    *d_factor_d_depth = 0.0;
    return 0.0;
  }
  *d_factor_d_depth = difference > 0.0 ? -1.0 / support : difference < 0.0 ? 1.0 / support : 0.0;
  return 1.0 - std::abs(difference) / support;
}

SimilarityTerm::SimilarityTerm(const CameraIntrinsics& intrinsics,
                               std::shared_ptr<const SimilarityFactor> factor,
                               double exponent_cutoff)
    : intrinsics_(intrinsics),
      focal_(std::sqrt(intrinsics.fx * intrinsics.fy)),
      factor_(std::move(factor)),
      exponent_cutoff_(exponent_cutoff) {
  if (!(intrinsics.fx > 0.0) || !(intrinsics.fy > 0.0) || !std::isfinite(focal_)) {
    throw std::invalid_argument("SimilarityTerm: focal lengths must be finite and > 0");
  }
  if (!factor_) throw std::invalid_argument("SimilarityTerm: no similarity factor");
  if (!(exponent_cutoff > 0.0)) throw std::invalid_argument("SimilarityTerm: cutoff must be > 0");
}

void SimilarityTerm::SetImage(std::vector<ImageGaussian> image) {
  image_ = std::move(image);
  // Stable, so equal x keep the quadtree's order: the sums are deterministic.
  std::stable_sort(
      image_.begin(), image_.end(),
      [](const ImageGaussian& a, const ImageGaussian& b) { return a.center.x() < b.center.x(); });
  auto grid = std::make_shared<const GaussianGrid>(image_, exponent_cutoff_);
  // E(C_I, C_I): every ordered pair, each Gaussian with itself included.
  normalization_ = 0.0;
  for (int a = 0; a < grid->size(); ++a) {
    normalization_ += ImageSelfOverlap(*grid, exponent_cutoff_, a);
  }
  grid_ = std::move(grid);
}

double SimilarityTerm::Evaluate(const EnergyState& state, PoseGradient* gradient,
                                EnergyCounters* counters) const {
  if (image_.empty() || !(normalization_ > 0.0)) return 0.0;
  const std::vector<PosedGaussian>& model = *state.gaussians;
  std::vector<Eigen::Vector3d> d_centres;
  if (gradient) d_centres.assign(model.size(), Eigen::Vector3d::Zero());
  double sum = 0.0;
  std::int64_t pairs = 0;
  for (size_t h = 0; h < model.size(); ++h) {
    const PosedGaussian& g = model[h];
    const double z = g.center.z();
    if (!(z > g.sigma)) continue;  // at or behind the camera: not seen
    Projected p;
    p.u = intrinsics_.fx * g.center.x() / z + intrinsics_.cx;
    p.v = intrinsics_.fy * g.center.y() / z + intrinsics_.cy;
    const double sigma_p = g.sigma * focal_ / z;
    p.sp = sigma_p * sigma_p;
    p.model_depth = z - g.sigma;
    SimilarityFactor::LinearDepthForm form;
    PairSums sums;
    if (!factor_->GetLinearDepthForm(g, &form)) {
      sums = GenericFactorPairs(*grid_, exponent_cutoff_, p, *factor_, g, image_, gradient);
    } else if (gradient) {
      sums = LinearFactorPairs<true>(*grid_, exponent_cutoff_, p, form, g.label);
    } else {
      sums = LinearFactorPairs<false>(*grid_, exponent_cutoff_, p, form, g.label);
    }
    sum += sums.value;
    pairs += sums.pairs;
    if (!gradient) continue;
    // d D / d u = -D du / s, likewise v; d log D / d s_p^2 = 1 / s_p^2 - 1 / s + e / s;
    // then through u = fx x / z + cx, v likewise, s_p^2 = (sigma f / z)^2 and
    // d_p = z - sigma.
    const double d_u = -sums.du, d_v = -sums.dv;
    const double d_sp = sums.value / p.sp - sums.inv + sums.exponent_inv;
    const double du_dz = -(p.u - intrinsics_.cx) / z, dv_dz = -(p.v - intrinsics_.cy) / z;
    const double dsp_dz = -2.0 * p.sp / z;
    const Eigen::Vector3d d_centre(d_u * intrinsics_.fx / z, d_v * intrinsics_.fy / z,
                                   d_u * du_dz + d_v * dv_dz + d_sp * dsp_dz + sums.depth);
    d_centres[h] = d_centre / normalization_;
  }
  if (counters) counters->gaussian_pairs += pairs;
  if (gradient) AddCentreGradients(state, d_centres, gradient);
  return sum / normalization_;
}

}  // namespace handloop::tracker

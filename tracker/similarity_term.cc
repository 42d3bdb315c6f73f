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

// Where one model Gaussian's spans, exps and per-level constants lie in a Workspace.
struct Prepared {
  size_t span_begin = 0, span_end = 0, exp_begin = 0, exp_end = 0, level_begin = 0;
};

// Per-thread buffers of the pair loops, reused across calls: no allocation per
// evaluation once grown, and Evaluate stays const and thread-safe.
struct Workspace {
  std::vector<Span> spans;
  std::vector<double> exps;  // per lane: minus the exponent, then its exp
  std::vector<double> level_inv, level_scale;
  // Exclusivity: A_q and then g'(A_q / T_q) per grid item (padded), and where each
  // model Gaussian's spans, exps and level constants start.
  std::vector<double> explained, slope;
  std::vector<Prepared> prepared;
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

// What the pair loops do with each pair's f D for the exclusivity: nothing (off), add
// it to A_q (kScatter), or weigh it and its derivatives by g'(A_q / T_q) (kWeighted).
enum class Exclusive { kOff, kScatter, kWeighted };

// Pass 3: the pairs of a span, two per step, branch-free: lanes outside the span, the
// depth support, the cutoff or the label are masked to zero. explained and slope are
// per grid item (kScatter, kWeighted).
template <bool kGradient, bool kUniform, Exclusive kMode>
const double* SpanPairs(const GaussianGrid& grid, const Span& span, const LinearModel& m,
                        Vec2 level_inv, Vec2 level_scale, const double* exps, LinearSums* sums,
                        double* explained, const double* slope) {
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
    Vec2 overlap = scale * internal::Load(exps);
    if constexpr (kMode == Exclusive::kWeighted) overlap *= internal::Load(slope + i);
    const Vec2 weighted = internal::Select(ok, (1.0 - distance * m.inv_support) * overlap);
    if constexpr (kMode == Exclusive::kScatter) {
      const Vec2 sum = internal::Load(explained + i) + weighted;
      std::memcpy(explained + i, &sum, sizeof(sum));
    }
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

LinearModel MakeLinearModel(double cutoff, const Projected& p,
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
  return m;
}

// Passes 1 and 2 for one model Gaussian under a SimilarityFactor::LinearDepthForm: its
// spans, per-level constants and exps, stored in w from the offsets in *at (which
// gets their ends). The exps run as one loop of independent lanes rather than a long
// dependency chain inside the pair loop. Only items from first_item on, in levels
// from first_level on.
void PrepareLinear(const GaussianGrid& grid, double cutoff, const Projected& p,
                   const LinearModel& m, Workspace* w, Prepared* at, int first_item = 0,
                   size_t first_level = 0) {
  const std::vector<GaussianGrid::Level>& levels = grid.levels();
  size_t spans = at->span_begin;
  if (w->level_inv.size() < at->level_begin + levels.size()) {
    w->level_inv.resize(at->level_begin + levels.size());
    w->level_scale.resize(at->level_begin + levels.size());
  }
  double* const level_inv = w->level_inv.data() + at->level_begin;
  double* const level_scale = w->level_scale.data() + at->level_begin;
  size_t lanes = 0;
  for (size_t l = first_level; l < levels.size(); ++l) {
    const double sq = levels[l].max_sigma_squared;
    level_inv[l] = 1.0 / (p.sp + sq);
    level_scale[l] = 2.0 * M_PI * p.sp * sq * level_inv[l];
    const double reach = std::sqrt(2.0 * (p.sp + sq) * cutoff) * kReachSlack;
    grid.ForEachSpan(levels[l], p.u, p.v, reach, [&](int begin, int end) {
      begin = std::max(begin, first_item);
      if (begin >= end) return;
      AddSpan(w, &spans, {begin, end, static_cast<int>(l)});
      lanes += static_cast<size_t>(end - begin + 1) & ~size_t{1};
    });
  }
  at->span_end = spans;
  at->exp_end = at->exp_begin + lanes;
  if (w->exps.size() < at->exp_end) w->exps.resize(at->exp_end);

  double* exps = w->exps.data() + at->exp_begin;
  for (size_t k = at->span_begin; k < at->span_end; ++k) {
    const Span& span = w->spans[k];
    const Vec2 inv = internal::Broadcast(level_inv[span.level]);
    exps = levels[span.level].uniform ? SpanExponents<true>(grid, span, m, inv, exps)
                                      : SpanExponents<false>(grid, span, m, inv, exps);
  }
  for (size_t k = at->exp_begin; k < at->exp_end; k += 2) {
    const Vec2 e = internal::ExpNonPositive(internal::Load(w->exps.data() + k));
    std::memcpy(w->exps.data() + k, &e, sizeof(e));
  }
}

// Pass 3 over what PrepareLinear stored at `at`.
template <bool kGradient, Exclusive kMode>
PairSums SumLinear(const GaussianGrid& grid, const LinearModel& m, double support,
                   const Workspace& w, const Prepared& at, double* explained, const double* slope) {
  const std::vector<GaussianGrid::Level>& levels = grid.levels();
  LinearSums sums;
  const double* next = w.exps.data() + at.exp_begin;
  for (size_t k = at.span_begin; k < at.span_end; ++k) {
    const Span& span = w.spans[k];
    const Vec2 inv = internal::Broadcast(w.level_inv[at.level_begin + span.level]);
    const Vec2 scale = internal::Broadcast(w.level_scale[at.level_begin + span.level]);
    next = levels[span.level].uniform
               ? SpanPairs<kGradient, true, kMode>(grid, span, m, inv, scale, next, &sums,
                                                   explained, slope)
               : SpanPairs<kGradient, false, kMode>(grid, span, m, inv, scale, next, &sums,
                                                    explained, slope);
  }
  PairSums result;
  result.value = internal::Sum(sums.value);
  result.pairs = internal::CountSet(sums.pairs);
  if constexpr (kGradient) {
    result.du = internal::Sum(sums.du);
    result.dv = internal::Sum(sums.dv);
    result.inv = internal::Sum(sums.inv);
    result.exponent_inv = internal::Sum(sums.exponent_inv);
    result.depth = internal::Sum(sums.depth) / support;
  }
  return result;
}

// The same for any factor: one virtual call per pair within its depth support.
// explained, when not null, gets each pair's f D added at its item; slope, when not
// null, weighs each pair by its item's entry.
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

// E(C_I, C_I) of item `a` with itself and with every later item (times 2: both
// orders), later items being at its own level or above. Passes as PrepareLinear's and
// SumLinear's. r, when not null, gets each pair's D_ab added to r[a] and r[b] and D_aa
// to r[a]: over every a, r[a] = R_a = sum_b D_ab.
double ImageSelfOverlap(const GaussianGrid& grid, double cutoff, int a, double* r) {
  const double sa = grid.sigma_squared()[a];
  const Projected p{grid.x()[a], grid.y()[a], sa, 0.0};
  LinearModel m;  // only the centre and sigma^2 are used
  m.u = internal::Broadcast(p.u);
  m.v = internal::Broadcast(p.v);
  m.sp = internal::Broadcast(sa);
  m.two_pi_sp = internal::Broadcast(2.0 * M_PI * sa);
  Workspace& w = ThreadWorkspace();
  const std::vector<GaussianGrid::Level>& levels = grid.levels();
  Prepared at;
  PrepareLinear(grid, cutoff, p, m, &w, &at, a + 1, grid.level_of(a));
  const Span* const spans_end = w.spans.data() + at.span_end;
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
      const Vec2 overlap = internal::Select(ok, scale * internal::Load(next));
      sum += overlap;
      if (r) {
        const Vec2 total = internal::Load(r + i) + overlap;
        std::memcpy(r + i, &total, sizeof(total));
      }
    }
  }
  if (r) r[a] += Overlap2d(sa, sa, 0.0) + internal::Sum(sum);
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
                               double exponent_cutoff, const ExclusivityConfig& exclusivity,
                               double surface_depth_scale)
    : intrinsics_(intrinsics),
      focal_(std::sqrt(intrinsics.fx * intrinsics.fy)),
      factor_(std::move(factor)),
      exponent_cutoff_(exponent_cutoff),
      exclusivity_(exclusivity),
      surface_depth_scale_(surface_depth_scale) {
  if (!(intrinsics.fx > 0.0) || !(intrinsics.fy > 0.0) || !std::isfinite(focal_)) {
    throw std::invalid_argument("SimilarityTerm: focal lengths must be finite and > 0");
  }
  if (!factor_) throw std::invalid_argument("SimilarityTerm: no similarity factor");
  if (!(exponent_cutoff > 0.0)) throw std::invalid_argument("SimilarityTerm: cutoff must be > 0");
  if (!(exclusivity.cap_scale >= 0.0) || !std::isfinite(exclusivity.cap_scale) ||
      !(exclusivity.sharpness > 0.0) || !std::isfinite(exclusivity.sharpness)) {
    throw std::invalid_argument(
        "SimilarityTerm: exclusivity cap_scale must be >= 0 and sharpness > 0, both finite");
  }
  if (!std::isfinite(surface_depth_scale)) {
    throw std::invalid_argument("SimilarityTerm: surface_depth_scale must be finite");
  }
}

void SimilarityTerm::SetImage(std::vector<ImageGaussian> image) {
  image_ = std::move(image);
  // Stable, so equal x keep the quadtree's order: the sums are deterministic.
  std::stable_sort(
      image_.begin(), image_.end(),
      [](const ImageGaussian& a, const ImageGaussian& b) { return a.center.x() < b.center.x(); });
  auto grid = std::make_shared<const GaussianGrid>(image_, exponent_cutoff_);
  // E(C_I, C_I): every ordered pair, each Gaussian with itself included; with the
  // exclusivity also each item's R_q, kept as 1 / T_q.
  const bool exclusive = exclusivity_.cap_scale > 0.0;
  std::vector<double> r(exclusive ? grid->size() + GaussianGrid::kPadding : 0, 0.0);
  normalization_ = 0.0;
  for (int a = 0; a < grid->size(); ++a) {
    normalization_ += ImageSelfOverlap(*grid, exponent_cutoff_, a, exclusive ? r.data() : nullptr);
  }
  for (double& value : r) value = value > 0.0 ? 1.0 / (exclusivity_.cap_scale * value) : 0.0;
  inverse_caps_ = std::make_shared<const std::vector<double>>(std::move(r));
  grid_ = std::move(grid);
}

double SimilarityTerm::Evaluate(const EnergyState& state, PoseGradient* gradient,
                                EnergyCounters* counters) const {
  if (image_.empty() || !(normalization_ > 0.0)) return 0.0;
  const std::vector<PosedGaussian>& model = *state.gaussians;
  const GaussianGrid& grid = *grid_;
  // Projection (section 3.2); false when at or behind the camera (not seen).
  const auto project = [&](const PosedGaussian& g, Projected* p) {
    const double z = g.center.z();
    if (!(z > g.sigma)) return false;
    p->u = intrinsics_.fx * g.center.x() / z + intrinsics_.cx;
    p->v = intrinsics_.fy * g.center.y() / z + intrinsics_.cy;
    const double sigma_p = g.sigma * focal_ / z;
    p->sp = sigma_p * sigma_p;
    p->model_depth = z - surface_depth_scale_ * g.sigma;
    return true;
  };
  // d D / d u = -D du / s, likewise v; d log D / d s_p^2 = 1 / s_p^2 - 1 / s + e / s;
  // then through u = fx x / z + cx, v likewise, s_p^2 = (sigma f / z)^2 and
  // d_p = z - k sigma.
  const auto centre_gradient = [&](const PairSums& sums, const Projected& p,
                                   double z) -> Eigen::Vector3d {
    const double d_u = -sums.du, d_v = -sums.dv;
    const double d_sp = sums.value / p.sp - sums.inv + sums.exponent_inv;
    const double du_dz = -(p.u - intrinsics_.cx) / z, dv_dz = -(p.v - intrinsics_.cy) / z;
    const double dsp_dz = -2.0 * p.sp / z;
    return Eigen::Vector3d(d_u * intrinsics_.fx / z, d_v * intrinsics_.fy / z,
                           d_u * du_dz + d_v * dv_dz + d_sp * dsp_dz + sums.depth) /
           normalization_;
  };
  std::vector<Eigen::Vector3d> d_centres;
  if (gradient) d_centres.assign(model.size(), Eigen::Vector3d::Zero());
  Workspace& w = ThreadWorkspace();
  const bool exclusive = exclusivity_.cap_scale > 0.0;
  double* explained = nullptr;
  if (exclusive) {
    w.explained.assign(grid.size() + GaussianGrid::kPadding, 0.0);
    explained = w.explained.data();
    w.prepared.assign(model.size(), Prepared());
  }
  double sum = 0.0;
  std::int64_t pairs = 0;
  Prepared next;  // exclusivity with the gradient: every model Gaussian's data is kept
  for (size_t h = 0; h < model.size(); ++h) {
    const PosedGaussian& g = model[h];
    Projected p;
    if (!project(g, &p)) continue;
    SimilarityFactor::LinearDepthForm form;
    const bool linear = factor_->GetLinearDepthForm(g, &form);
    PairSums sums;
    if (!linear) {
      sums = GenericFactorPairs(grid, exponent_cutoff_, p, *factor_, g, image_,
                                gradient && !exclusive, explained, nullptr);
    } else {
      const LinearModel m = MakeLinearModel(exponent_cutoff_, p, form, g.label);
      Prepared at = exclusive && gradient ? next : Prepared();
      PrepareLinear(grid, exponent_cutoff_, p, m, &w, &at);
      if (exclusive) {
        sums =
            SumLinear<false, Exclusive::kScatter>(grid, m, form.support, w, at, explained, nullptr);
        if (gradient) {
          w.prepared[h] = at;
          next.span_begin = at.span_end;
          next.exp_begin = at.exp_end;
          next.level_begin = at.level_begin + grid.levels().size();
        }
      } else if (gradient) {
        sums = SumLinear<true, Exclusive::kOff>(grid, m, form.support, w, at, nullptr, nullptr);
      } else {
        sums = SumLinear<false, Exclusive::kOff>(grid, m, form.support, w, at, nullptr, nullptr);
      }
    }
    pairs += sums.pairs;
    if (exclusive) continue;
    sum += sums.value;
    if (gradient) d_centres[h] = centre_gradient(sums, p, g.center.z());
  }
  if (counters) counters->gaussian_pairs += pairs;
  if (exclusive) {
    // sum_q T_q g(A_q / T_q) = sum_q A_q (1 + x^n)^(-1/n), x = A_q / T_q, with slope
    // g'(x) = (1 + x^n)^(-1/n - 1); A_q = 0 adds nothing (slope 1 there).
    w.slope.assign(grid.size() + GaussianGrid::kPadding, 1.0);
    const double n = exclusivity_.sharpness;
    const double* inverse_caps = inverse_caps_->data();
    for (int q = 0; q < grid.size(); ++q) {
      const double a = explained[q];
      if (a == 0.0) continue;
      const double x = a * inverse_caps[q];
      double base, root;
      if (n == 4.0) {
        const double x2 = x * x;
        base = 1.0 + x2 * x2;
        root = 1.0 / std::sqrt(std::sqrt(base));
      } else {
        base = 1.0 + std::pow(x, n);
        root = std::pow(base, -1.0 / n);
      }
      sum += a * root;
      w.slope[q] = root / base;
    }
    if (gradient) {
      // The pairs again, each weighted by its image Gaussian's slope.
      for (size_t h = 0; h < model.size(); ++h) {
        const PosedGaussian& g = model[h];
        Projected p;
        if (!project(g, &p)) continue;
        SimilarityFactor::LinearDepthForm form;
        PairSums sums;
        if (!factor_->GetLinearDepthForm(g, &form)) {
          sums = GenericFactorPairs(grid, exponent_cutoff_, p, *factor_, g, image_, true, nullptr,
                                    w.slope.data());
        } else {
          const LinearModel m = MakeLinearModel(exponent_cutoff_, p, form, g.label);
          sums = SumLinear<true, Exclusive::kWeighted>(grid, m, form.support, w, w.prepared[h],
                                                       nullptr, w.slope.data());
        }
        d_centres[h] = centre_gradient(sums, p, g.center.z());
      }
    }
  }
  if (gradient) AddCentreGradients(state, d_centres, gradient);
  return sum / normalization_;
}

}  // namespace handloop::tracker

#include "tracker/similarity_term.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "tracker/internal/gaussian_grid.h"
#include "tracker/internal/similarity_pairs.h"

namespace handloop::tracker {

using internal::Exclusive;
using internal::GaussianGrid;
using internal::PairSums;
using internal::Prepared;
using internal::Projected;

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

LabelSimilarityFactor::LabelSimilarityFactor(double radius_of_influence_mm)
    : radius_(radius_of_influence_mm) {
  if (!(radius_ > 0.0 && std::isfinite(radius_))) {
    throw std::invalid_argument(
        "LabelSimilarityFactor: the radius of influence must be finite "
        "and > 0, got " +
        std::to_string(radius_));
  }
}

double LabelSimilarityFactor::Factor(const PosedGaussian& model, double model_depth,
                                     const ImageGaussian& image, double* d_factor_d_depth) const {
  const double difference = model_depth - image.depth;
  const double support = 2.0 * radius_;
  if (model.label != image.label || std::abs(difference) >= support) {
    *d_factor_d_depth = 0.0;
    return 0.0;
  }
  *d_factor_d_depth = difference > 0.0 ? -1.0 / support : difference < 0.0 ? 1.0 / support : 0.0;
  return 1.0 - std::abs(difference) / support;
}

namespace {

// Throws std::invalid_argument unless the cutoff and exclusivity options are valid.
void CheckImageOptions(double exponent_cutoff, const ExclusivityConfig& exclusivity) {
  if (!(exponent_cutoff > 0.0)) throw std::invalid_argument("SimilarityTerm: cutoff must be > 0");
  if (!(exclusivity.cap_scale >= 0.0) || !std::isfinite(exclusivity.cap_scale) ||
      !(exclusivity.sharpness > 0.0) || !std::isfinite(exclusivity.sharpness)) {
    throw std::invalid_argument(
        "SimilarityTerm: exclusivity cap_scale must be >= 0 and sharpness > 0, both finite");
  }
}

}  // namespace

SimilarityImage::SimilarityImage(std::vector<ImageGaussian> gaussians, double exponent_cutoff,
                                 const ExclusivityConfig& exclusivity)
    : gaussians_(std::move(gaussians)),
      exponent_cutoff_(exponent_cutoff),
      exclusivity_(exclusivity) {
  CheckImageOptions(exponent_cutoff, exclusivity);
  // The grid orders the items by level and cell, stable in the input order (no sort
  // here: it cost more than the rest of the grid), so the sums are deterministic.
  grid_ = std::make_unique<const GaussianGrid>(gaussians_, exponent_cutoff_);
  // E(C_I, C_I): every ordered pair, each Gaussian with itself included; with the
  // exclusivity also each item's R_q, kept as 1 / T_q.
  const bool exclusive = exclusivity_.cap_scale > 0.0;
  if (exclusive) inverse_caps_.assign(grid_->size() + GaussianGrid::kPadding, 0.0);
  for (int a = 0; a < grid_->size(); ++a) {
    normalization_ += internal::ImageSelfOverlap(*grid_, exponent_cutoff_, a,
                                                 exclusive ? inverse_caps_.data() : nullptr);
  }
  for (double& value : inverse_caps_) {
    value = value > 0.0 ? 1.0 / (exclusivity_.cap_scale * value) : 0.0;
  }
}

SimilarityImage::~SimilarityImage() = default;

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
  CheckImageOptions(exponent_cutoff, exclusivity);
  if (!std::isfinite(surface_depth_scale)) {
    throw std::invalid_argument("SimilarityTerm: surface_depth_scale must be finite");
  }
}

std::shared_ptr<const SimilarityImage> SimilarityTerm::MakeImage(
    std::vector<ImageGaussian> image) const {
  return std::make_shared<const SimilarityImage>(std::move(image), exponent_cutoff_, exclusivity_);
}

void SimilarityTerm::SetImage(std::shared_ptr<const SimilarityImage> image) {
  if (!image) throw std::invalid_argument("SimilarityTerm::SetImage: no image");
  // Exact comparisons: the index and caps depend on these values exactly.
  if (image->exponent_cutoff() != exponent_cutoff_ ||
      image->exclusivity().cap_scale != exclusivity_.cap_scale ||
      image->exclusivity().sharpness != exclusivity_.sharpness) {
    throw std::invalid_argument(
        "SimilarityTerm::SetImage: the image was built with another cutoff or exclusivity");
  }
  image_ = std::move(image);
}

const std::vector<ImageGaussian>& SimilarityTerm::image() const {
  static const std::vector<ImageGaussian> kNone;
  return image_ ? image_->gaussians() : kNone;
}

double SimilarityTerm::Evaluate(const EnergyState& state, PoseGradient* gradient,
                                EnergyCounters* counters) const {
  if (!image_ || image_->gaussians().empty() || !(image_->normalization() > 0.0)) return 0.0;
  const std::vector<PosedGaussian>& model = *state.gaussians;
  const GaussianGrid& grid = image_->grid();
  const std::vector<ImageGaussian>& image = image_->gaussians();
  const double normalization = image_->normalization();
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
           normalization;
  };
  std::vector<Eigen::Vector3d> d_centres;
  if (gradient) d_centres.assign(model.size(), Eigen::Vector3d::Zero());
  internal::Workspace& w = internal::ThreadWorkspace();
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
      sums = internal::GenericFactorPairs(grid, exponent_cutoff_, p, *factor_, g, image,
                                          gradient && !exclusive, explained, nullptr);
    } else {
      Prepared at = exclusive && gradient ? next : Prepared();
      internal::PrepareLinear(grid, exponent_cutoff_, p, true, &w, &at);
      const Exclusive mode = exclusive ? Exclusive::kScatter : Exclusive::kOff;
      sums = internal::SumLinear(grid, exponent_cutoff_, p, form, g.label, gradient && !exclusive,
                                 mode, w, at, explained, nullptr);
      if (exclusive && gradient) {
        w.prepared[h] = at;
        next.span_begin = at.span_end;
        next.exp_begin = at.exp_end;
        next.table_begin = at.table_end;
        next.level_begin = at.level_begin + grid.levels().size();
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
    const double* inverse_caps = image_->inverse_caps().data();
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
          sums = internal::GenericFactorPairs(grid, exponent_cutoff_, p, *factor_, g, image, true,
                                              nullptr, w.slope.data());
        } else {
          sums =
              internal::SumLinear(grid, exponent_cutoff_, p, form, g.label, true,
                                  Exclusive::kWeighted, w, w.prepared[h], nullptr, w.slope.data());
        }
        d_centres[h] = centre_gradient(sums, p, g.center.z());
      }
    }
  }
  if (gradient) AddCentreGradients(state, d_centres, gradient);
  return sum / normalization;
}

}  // namespace handloop::tracker

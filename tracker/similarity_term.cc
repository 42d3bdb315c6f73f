#include "tracker/similarity_term.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tracker/gaussian_overlap.h"

namespace handloop::tracker {
namespace {

// Image Gaussians whose centre x lies in [x_low, x_high]: a range of the sorted list.
std::pair<size_t, size_t> RangeInX(const std::vector<ImageGaussian>& sorted, double x_low,
                                   double x_high) {
  const auto below = [](const ImageGaussian& g, double x) { return g.center.x() < x; };
  const auto first = std::lower_bound(sorted.begin(), sorted.end(), x_low, below);
  const auto last = std::lower_bound(first, sorted.end(), std::nextafter(x_high, HUGE_VAL), below);
  return {static_cast<size_t>(first - sorted.begin()), static_cast<size_t>(last - sorted.begin())};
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
  max_image_sigma_squared_ = 0.0;
  for (const ImageGaussian& g : image_) {
    max_image_sigma_squared_ = std::max(max_image_sigma_squared_, g.sigma * g.sigma);
  }
  // E(C_I, C_I): every ordered pair, each Gaussian with itself included.
  normalization_ = 0.0;
  const double reach = std::sqrt(2.0 * 2.0 * max_image_sigma_squared_ * exponent_cutoff_);
  for (size_t p = 0; p < image_.size(); ++p) {
    const ImageGaussian& a = image_[p];
    const double sa = a.sigma * a.sigma;
    for (size_t q = p; q < image_.size() && image_[q].center.x() - a.center.x() <= reach; ++q) {
      const ImageGaussian& b = image_[q];
      const double sb = b.sigma * b.sigma;
      const double distance_squared = (a.center - b.center).squaredNorm();
      if (distance_squared / (2.0 * (sa + sb)) > exponent_cutoff_) continue;
      normalization_ += (p == q ? 1.0 : 2.0) * Overlap2d(sa, sb, distance_squared);
    }
  }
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
    const double u = intrinsics_.fx * g.center.x() / z + intrinsics_.cx;
    const double v = intrinsics_.fy * g.center.y() / z + intrinsics_.cy;
    const double sigma_p = g.sigma * focal_ / z;
    const double sp = sigma_p * sigma_p;
    const double model_depth = z - g.sigma;
    const double depth_support = factor_->DepthSupport(g);
    // Pairs beyond the cutoff in x alone cannot count.
    const double reach = std::sqrt(2.0 * (sp + max_image_sigma_squared_) * exponent_cutoff_);
    const auto [first, last] = RangeInX(image_, u - reach, u + reach);
    Eigen::Vector3d d_centre = Eigen::Vector3d::Zero();
    for (size_t q = first; q < last; ++q) {
      const ImageGaussian& image = image_[q];
      if (std::abs(model_depth - image.depth) >= depth_support) continue;
      const double sq = image.sigma * image.sigma;
      const double du = u - image.center.x(), dv = v - image.center.y();
      const double distance_squared = du * du + dv * dv;
      const double sum_sigma = sp + sq;
      if (distance_squared / (2.0 * sum_sigma) > exponent_cutoff_) continue;
      ++pairs;
      double d_factor_d_depth = 0.0;
      const double factor = factor_->Factor(g, model_depth, image, &d_factor_d_depth);
      if (factor == 0.0 && d_factor_d_depth == 0.0) continue;
      const double overlap = Overlap2d(sp, sq, distance_squared);
      sum += factor * overlap;
      if (!gradient) continue;
      // d overlap / d u, d v, and through sigma_p^2 = (sigma f / z)^2 in z.
      const double d_overlap_du = -overlap * du / sum_sigma;
      const double d_overlap_dv = -overlap * dv / sum_sigma;
      const double d_overlap_dsp = overlap * LogOverlap2dBySigmaSquared(sp, sq, distance_squared);
      const double du_dx = intrinsics_.fx / z, dv_dy = intrinsics_.fy / z;
      const double du_dz = -(u - intrinsics_.cx) / z, dv_dz = -(v - intrinsics_.cy) / z;
      const double dsp_dz = -2.0 * sp / z;
      d_centre.x() += factor * d_overlap_du * du_dx;
      d_centre.y() += factor * d_overlap_dv * dv_dy;
      d_centre.z() +=
          factor * (d_overlap_du * du_dz + d_overlap_dv * dv_dz + d_overlap_dsp * dsp_dz) +
          d_factor_d_depth * overlap;  // d model_depth / d z = 1
    }
    if (gradient) d_centres[h] = d_centre / normalization_;
  }
  if (counters) counters->gaussian_pairs += pairs;
  if (gradient) AddCentreGradients(state, d_centres, gradient);
  return sum / normalization_;
}

}  // namespace handloop::tracker

// E_sim, the 2.5D similarity of the projected model and the depth's Gaussians (paper
// equations 3-6):
//   E_sim = 1 / E(C_I, C_I) * sum_p sum_q factor(p, q) D_pq,
// D_pq the 2D overlap of projected model Gaussian p and image Gaussian q. Model
// Gaussians project scaled-orthographically: mu_p = K mu_h, sigma_p = sigma_h f / z with
// f = sqrt(fx fy) (the paper's single focal length), surface depth d_p = z - k sigma_h
// (k = 1 in the paper, surface_depth_scale here).
// The factor is pluggable: the depth factor of equation 6 (the depth-only energy) or
// the label factor of section 4.3 (the detection-guided energy).
#ifndef HANDLOOP_TRACKER_SIMILARITY_TERM_H_
#define HANDLOOP_TRACKER_SIMILARITY_TERM_H_

#include <memory>
#include <vector>

#include "tracker/camera.h"
#include "tracker/depth_gaussians.h"
#include "tracker/energy_term.h"

namespace handloop::tracker {
namespace internal {
class GaussianGrid;
}  // namespace internal

// How much a model/image Gaussian pair counts, from their depths (and labels).
class SimilarityFactor {
 public:
  virtual ~SimilarityFactor() = default;
  // The factor in [0, 1] of model Gaussian `model` at surface depth model_depth and
  // image Gaussian `image`; *d_factor_d_depth gets its derivative in model_depth
  // (0 where it is flat or zero).
  virtual double Factor(const PosedGaussian& model, double model_depth, const ImageGaussian& image,
                        double* d_factor_d_depth) const = 0;
  // The factor is zero when |model_depth - image.depth| >= this (for culling).
  virtual double DepthSupport(const PosedGaussian& model) const = 0;

  // A closed form the pair loop can evaluate itself, vectorized, instead of calling
  // Factor per pair:
  //   factor = max(0, 1 - |model_depth - image.depth| / support)
  //            * (match_labels ? [model.label == image.label] : 1),
  // with derivative -sign(model_depth - image.depth) / support where it is non-zero
  // (0 at equal depths), and support == DepthSupport(model).
  struct LinearDepthForm {
    double support = 0.0;
    bool match_labels = false;
  };
  // True, with *form set, when Factor is exactly that form for `model`. The default
  // says no: SimilarityTerm then calls Factor for every pair within DepthSupport.
  virtual bool GetLinearDepthForm(const PosedGaussian& /*model*/, LinearDepthForm* /*form*/) const {
    return false;
  }
};

// Equation 6: 1 - |d_p - d_q| / (2 sigma_h), zero beyond 2 sigma_h.
class DepthSimilarityFactor : public SimilarityFactor {
 public:
  double Factor(const PosedGaussian& model, double model_depth, const ImageGaussian& image,
                double* d_factor_d_depth) const override;
  double DepthSupport(const PosedGaussian& model) const override { return 2.0 * model.sigma; }
  bool GetLinearDepthForm(const PosedGaussian& model, LinearDepthForm* form) const override {
    form->support = DepthSupport(model);
    form->match_labels = false;
    return true;
  }
};

// Section 4.3's label similarity factor, for the detection-guided energy: 0 when the
// labels differ (the model Gaussian's preassigned part against the quad's majority
// forest label) or |d_p - d_q| >= 2 R_i, else 1 - |d_p - d_q| / (2 R_i). R_i, the radius
// of influence, is 200 mm in the paper: far wider than the depth factor's 2 sigma_h,
// so labels pull a model part onto its detected part from well off the surface.
class LabelSimilarityFactor : public SimilarityFactor {
 public:
  // Throws std::invalid_argument unless radius_of_influence_mm is finite and > 0.
  explicit LabelSimilarityFactor(double radius_of_influence_mm = 200.0);
  double Factor(const PosedGaussian& model, double model_depth, const ImageGaussian& image,
                double* d_factor_d_depth) const override;
  double DepthSupport(const PosedGaussian& /*model*/) const override { return 2.0 * radius_; }
  bool GetLinearDepthForm(const PosedGaussian& model, LinearDepthForm* form) const override {
    form->support = DepthSupport(model);
    form->match_labels = true;
    return true;
  }
  double radius_of_influence_mm() const { return radius_; }

 private:
  double radius_;
};

// Soft exclusivity (not in the paper): image Gaussian q counts T_q g(A_q / T_q)
// instead of A_q = sum_p factor(p, q) D_pq, with T_q = cap_scale R_q,
// R_q = sum_q' D_qq' the image's own overlap with q (sum_q R_q = E(C_I, C_I)) and
// g(x) = x / (1 + x^n)^(1/n), n = sharpness: about x while the model explains less of
// q than T_q, saturating at T_q beyond, so data explained once pays nothing more for a
// second model Gaussian (hidden ones moved onto visible data). cap_scale 0: off
// (equation 5). Factors must be >= 0 with it.
struct ExclusivityConfig {
  double cap_scale = 0.0;
  double sharpness = 4.0;
};

// A frame's image Gaussians with what E_sim's pair loops need of them: the index they
// query, the normalization E(C_I, C_I) (all pairs, including each Gaussian with
// itself, under the cutoff) and, with the exclusivity, each Gaussian's cap. Built once
// per frame, O(N) in the Gaussians times those within reach of each; immutable, so
// every SimilarityTerm with the same cutoff and exclusivity can share one (a tracker's
// depth-only and detection-guided energies, each worker's).
class SimilarityImage {
 public:
  // Throws std::invalid_argument for a cutoff <= 0 or bad exclusivity options.
  SimilarityImage(std::vector<ImageGaussian> gaussians, double exponent_cutoff,
                  const ExclusivityConfig& exclusivity);
  ~SimilarityImage();
  SimilarityImage(const SimilarityImage&) = delete;
  SimilarityImage& operator=(const SimilarityImage&) = delete;

  const std::vector<ImageGaussian>& gaussians() const { return gaussians_; }
  double normalization() const { return normalization_; }
  double exponent_cutoff() const { return exponent_cutoff_; }
  const ExclusivityConfig& exclusivity() const { return exclusivity_; }
  const internal::GaussianGrid& grid() const { return *grid_; }
  // With the exclusivity, 1 / T_q per grid item (padded); else empty.
  const std::vector<double>& inverse_caps() const { return inverse_caps_; }

 private:
  std::vector<ImageGaussian> gaussians_;  // as given
  double exponent_cutoff_;
  ExclusivityConfig exclusivity_;
  std::unique_ptr<const internal::GaussianGrid> grid_;
  std::vector<double> inverse_caps_;
  double normalization_ = 0.0;
};

class SimilarityTerm : public EnergyTerm {
 public:
  // Pairs whose overlap exponent d^2 / (2 (s_p^2 + s_q^2)) exceeds exponent_cutoff are
  // skipped (they add less than exp(-cutoff) of a full overlap each); infinity keeps
  // every pair.
  // surface_depth_scale: k in d_p = z - k sigma_h. Throws std::invalid_argument for
  // bad intrinsics, cutoff or options.
  SimilarityTerm(const CameraIntrinsics& intrinsics, std::shared_ptr<const SimilarityFactor> factor,
                 double exponent_cutoff = 12.0, const ExclusivityConfig& exclusivity = {},
                 double surface_depth_scale = 1.0);

  // The frame's Gaussians, as a SimilarityImage built with this term's cutoff and
  // exclusivity (MakeImage). Once per frame.
  void SetImage(std::vector<ImageGaussian> image) { SetImage(MakeImage(std::move(image))); }
  // A frame's image built once and shared; throws std::invalid_argument when it was
  // built with another cutoff or exclusivity than this term's.
  void SetImage(std::shared_ptr<const SimilarityImage> image);
  std::shared_ptr<const SimilarityImage> MakeImage(std::vector<ImageGaussian> image) const;
  // The image's Gaussians and normalization (empty and 0 before any SetImage).
  const std::vector<ImageGaussian>& image() const;
  double normalization() const { return image_ ? image_->normalization() : 0.0; }

  // 0 for an empty image.
  double Evaluate(const EnergyState& state, PoseGradient* gradient,
                  EnergyCounters* counters) const override;

 private:
  CameraIntrinsics intrinsics_;
  double focal_;
  std::shared_ptr<const SimilarityFactor> factor_;
  double exponent_cutoff_;
  ExclusivityConfig exclusivity_;
  double surface_depth_scale_;
  // Shared by copies of the term and by other terms; replaced by SetImage.
  std::shared_ptr<const SimilarityImage> image_;
};

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_SIMILARITY_TERM_H_

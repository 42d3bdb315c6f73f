#include "tracker/similarity_term.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <opencv2/core.hpp>
#include <random>
#include <utility>
#include <vector>

#include "tests/tracker/energy_test_scenes.h"
#include "tracker/energy.h"
#include "tracker/gaussian_overlap.h"
#include "tracker/internal/gaussian_row.h"

namespace handloop::tracker {
namespace {

using testing::BasePose;
using testing::ProjectedModel;

double Similarity(const SimilarityTerm& term, const HandModel& model, const Pose& pose) {
  return testing::EvaluateTerm(term, model, pose, nullptr);
}

TEST(DepthSimilarityFactorTest, FallsLinearlyToZeroAtTwoSigma) {
  const DepthSimilarityFactor factor;
  PosedGaussian model{Eigen::Vector3d(0, 0, 400), 10.0, 0, 0};
  ImageGaussian image{};
  image.depth = 390.0;
  double derivative = 0.0;
  EXPECT_DOUBLE_EQ(factor.Factor(model, 390.0, image, &derivative), 1.0);
  EXPECT_DOUBLE_EQ(factor.Factor(model, 400.0, image, &derivative), 0.5);
  EXPECT_DOUBLE_EQ(derivative, -1.0 / 20.0);
  EXPECT_DOUBLE_EQ(factor.Factor(model, 380.0, image, &derivative), 0.5);
  EXPECT_DOUBLE_EQ(derivative, 1.0 / 20.0);
  EXPECT_DOUBLE_EQ(factor.Factor(model, 410.0, image, &derivative), 0.0);
  EXPECT_DOUBLE_EQ(derivative, 0.0);
}

TEST(LabelSimilarityFactorTest, MatchesLabelsAndFallsLinearlyToZeroAtTwiceTheRadius) {
  const LabelSimilarityFactor factor;  // R_i = 200 mm, the paper's
  EXPECT_EQ(factor.radius_of_influence_mm(), 200.0);
  PosedGaussian model{Eigen::Vector3d(0, 0, 400), 10.0, 0, 5};
  ImageGaussian image{};
  image.depth = 390.0;
  image.label = 5;
  double derivative = 1.0;
  EXPECT_DOUBLE_EQ(factor.Factor(model, 390.0, image, &derivative), 1.0);
  EXPECT_DOUBLE_EQ(factor.Factor(model, 590.0, image, &derivative), 0.5);
  EXPECT_DOUBLE_EQ(derivative, -1.0 / 400.0);
  EXPECT_DOUBLE_EQ(factor.Factor(model, 190.0, image, &derivative), 0.5);
  EXPECT_DOUBLE_EQ(derivative, 1.0 / 400.0);
  EXPECT_DOUBLE_EQ(factor.Factor(model, 790.0, image, &derivative), 0.0);
  EXPECT_DOUBLE_EQ(derivative, 0.0);
  image.label = 6;  // another part: nothing, however close
  EXPECT_DOUBLE_EQ(factor.Factor(model, 390.0, image, &derivative), 0.0);
  EXPECT_DOUBLE_EQ(derivative, 0.0);
  image.label = 0;  // not hand
  EXPECT_DOUBLE_EQ(factor.Factor(model, 390.0, image, &derivative), 0.0);
  image.label = 5;
  EXPECT_DOUBLE_EQ(LabelSimilarityFactor(50.0).Factor(model, 440.0, image, &derivative), 0.5);
}

TEST(LabelSimilarityFactorTest, RefusesARadiusThatIsNotPositiveAndFinite) {
  EXPECT_THROW(LabelSimilarityFactor(0.0), std::invalid_argument);
  EXPECT_THROW(LabelSimilarityFactor(-1.0), std::invalid_argument);
  EXPECT_THROW(LabelSimilarityFactor{std::numeric_limits<double>::quiet_NaN()},
               std::invalid_argument);
  EXPECT_THROW(LabelSimilarityFactor{std::numeric_limits<double>::infinity()},
               std::invalid_argument);
}

// Pose perturbations of 3-15 mm or degrees: one DOF at a time (i < 100), then all.
Pose Perturbed(const Pose& pose, int i, bool global_only, std::mt19937_64& random) {
  const auto uniform = [&random] { return (random() >> 11) * (1.0 / 9007199254740992.0); };
  const int dofs = global_only ? kThumbCmcFlex : kNumDofs;
  Pose perturbed = pose;
  const double size = 3.0 + 12.0 * uniform();
  const auto amount = [&](int dof) { return IsTranslation(dof) ? size : size * M_PI / 180.0; };
  if (i < 100) {
    const int dof = i % dofs;
    perturbed[dof] += (uniform() < 0.5 ? -1.0 : 1.0) * amount(dof);
  } else {
    for (int dof = 0; dof < dofs; ++dof) perturbed[dof] += (uniform() - 0.5) * 2.0 * amount(dof);
  }
  return perturbed;
}

std::vector<Pose> TruthPoses() {
  Pose bent = BasePose();
  bent[kIndexMcpFlex] = 0.8;
  bent[kMiddlePipFlex] = 1.0;
  bent[kGlobalRy] = 0.4;
  return {BasePose(), bent};
}

// A rigid move of the whole hand cannot raise the overlap of the mixture with its own
// image (the autocorrelation of a function peaks at zero shift).
TEST(SimilarityTermTest, ModelAlignedWithItsOwnProjectionBeatsEveryRigidPerturbation) {
  const CameraIntrinsics intrinsics;
  const HandModel model = DefaultHandModel();
  SimilarityTerm term(intrinsics, std::make_shared<DepthSimilarityFactor>());
  for (const Pose& truth : TruthPoses()) {
    term.SetImage(ProjectedModel(model, truth, intrinsics));
    const double aligned = Similarity(term, model, truth);
    EXPECT_GT(aligned, 0.0);
    std::mt19937_64 random(3);
    for (int i = 0; i < 200; ++i) {
      EXPECT_LT(Similarity(term, model, Perturbed(truth, i, true, random)), aligned) << i;
    }
  }
}

// Moving one finger onto its neighbour can raise E_sim alone (the finger's Gaussians
// then also overlap the neighbour's image): that is what E_col is for. With it, the
// full energy of the aligned pose beats every perturbation, articulated ones too.
TEST(SimilarityTermTest, AlignedPoseMaximizesTheFullEnergy) {
  const CameraIntrinsics intrinsics;
  const HandModel model = DefaultHandModel();
  Energy energy(model, intrinsics, std::make_shared<DepthSimilarityFactor>());
  for (const Pose& truth : TruthPoses()) {
    energy.SetImage(ProjectedModel(model, truth, intrinsics));
    const double aligned = energy.Evaluate(truth, nullptr);
    std::mt19937_64 random(5);
    for (int i = 0; i < 200; ++i) {
      EXPECT_LT(energy.Evaluate(Perturbed(truth, i, false, random), nullptr), aligned) << i;
    }
  }
}

// The depth factor through Factor only: SimilarityTerm's per-pair virtual path.
class GenericDepthFactor : public SimilarityFactor {
 public:
  double Factor(const PosedGaussian& model, double model_depth, const ImageGaussian& image,
                double* d_factor_d_depth) const override {
    return depth_.Factor(model, model_depth, image, d_factor_d_depth);
  }
  double DepthSupport(const PosedGaussian& model) const override {
    return depth_.DepthSupport(model);
  }

 private:
  DepthSimilarityFactor depth_;
};

// The label factor through Factor only (the per-pair virtual path).
class GenericLabelFactor : public SimilarityFactor {
 public:
  double Factor(const PosedGaussian& model, double model_depth, const ImageGaussian& image,
                double* d_factor_d_depth) const override {
    return labels_.Factor(model, model_depth, image, d_factor_d_depth);
  }
  double DepthSupport(const PosedGaussian& model) const override {
    return labels_.DepthSupport(model);
  }

 private:
  LabelSimilarityFactor labels_;
};

// The model's spheres at pose rendered as depth (front-most surface per pixel) and cut
// by the quadtree: image Gaussians on pixel lattices, one level per quad size, as the
// tracker's frames give.
std::vector<ImageGaussian> QuadtreeImage(const HandModel& model, const Pose& pose,
                                         const CameraIntrinsics& intrinsics) {
  const std::vector<PosedGaussian> gaussians =
      PoseGaussians(model, ForwardKinematics(model.skeleton, pose));
  cv::Mat depth(intrinsics.height, intrinsics.width, CV_16UC1, cv::Scalar(0));
  const double focal = std::sqrt(intrinsics.fx * intrinsics.fy);
  for (const PosedGaussian& g : gaussians) {
    const double z = g.center.z();
    const double u = intrinsics.fx * g.center.x() / z + intrinsics.cx;
    const double v = intrinsics.fy * g.center.y() / z + intrinsics.cy;
    const double radius = g.sigma * focal / z;
    for (int y = std::max(0, static_cast<int>(v - radius));
         y <= std::min(intrinsics.height - 1, static_cast<int>(v + radius)); ++y) {
      for (int x = std::max(0, static_cast<int>(u - radius));
           x <= std::min(intrinsics.width - 1, static_cast<int>(u + radius)); ++x) {
        const double r2 = ((x - u) * (x - u) + (y - v) * (y - v)) / (radius * radius);
        if (r2 >= 1.0) continue;
        const auto surface =
            static_cast<std::uint16_t>(std::lround(z - g.sigma * std::sqrt(1.0 - r2)));
        std::uint16_t& pixel = depth.at<std::uint16_t>(y, x);
        if (pixel == 0 || surface < pixel) pixel = surface;
      }
    }
  }
  return ComputeDepthGaussians(depth, DepthGaussiansConfig()).gaussians;
}

// A quadtree image's normalization against a direct sum over every ordered pair under
// the same cutoff.
TEST(SimilarityTermTest, QuadtreeImageNormalizationMatchesADirectSum) {
  const CameraIntrinsics intrinsics;
  const HandModel model = DefaultHandModel();
  const std::vector<ImageGaussian> image = QuadtreeImage(model, BasePose(), intrinsics);
  std::vector<int> sizes;
  for (const ImageGaussian& g : image) sizes.push_back(g.size);
  std::sort(sizes.begin(), sizes.end());
  ASSERT_GE(std::unique(sizes.begin(), sizes.end()) - sizes.begin(), 4);
  SimilarityTerm term(intrinsics, std::make_shared<DepthSimilarityFactor>());
  term.SetImage(image);
  double direct = 0.0;
  for (const ImageGaussian& a : image) {
    for (const ImageGaussian& b : image) {
      const double sa = a.sigma * a.sigma, sb = b.sigma * b.sigma;
      const double d2 = (a.center - b.center).squaredNorm();
      if (0.5 * d2 / (sa + sb) <= 12.0) direct += Overlap2d(sa, sb, d2);
    }
  }
  EXPECT_NEAR(term.normalization(), direct, 1e-12 * direct);
}

struct Evaluation {
  double value = 0.0;
  PoseGradient gradient = PoseGradient::Zero();
  std::int64_t pairs = 0;
};

Evaluation EvaluateWithCounters(const SimilarityTerm& term, const HandModel& model,
                                const Pose& pose) {
  Evaluation result;
  EnergyCounters counters;
  result.value = testing::EvaluateTerm(term, model, pose, &result.gradient, &counters);
  result.pairs = counters.gaussian_pairs;
  return result;
}

// The vectorized loop of a LinearDepthForm and the per-pair virtual calls agree: the
// same pairs, values and gradients to rounding.
TEST(SimilarityTermTest, LinearDepthFormMatchesPerPairFactorCalls) {
  const CameraIntrinsics intrinsics;
  const HandModel model = DefaultHandModel();
  // The model's projection (a sigma per Gaussian), and a quadtree's quads (one sigma per
  // level: the loops' uniform path) labelled by position.
  std::vector<ImageGaussian> projected = ProjectedModel(model, BasePose(), intrinsics);
  for (size_t i = 0; i < projected.size(); ++i) projected[i].label = model.gaussians[i].label;
  std::vector<ImageGaussian> quads = QuadtreeImage(model, BasePose(), intrinsics);
  for (ImageGaussian& q : quads) q.label = static_cast<int>(q.center.x() + q.center.y()) % 3;
  const std::vector<
      std::pair<std::shared_ptr<const SimilarityFactor>, std::shared_ptr<const SimilarityFactor>>>
      factors = {
          {std::make_shared<DepthSimilarityFactor>(), std::make_shared<GenericDepthFactor>()},
          {std::make_shared<LabelSimilarityFactor>(), std::make_shared<GenericLabelFactor>()}};
  ExclusivityConfig exclusive;
  exclusive.cap_scale = 0.5;
  for (const std::vector<ImageGaussian>& image : {projected, quads}) {
    for (const auto& [linear, generic] : factors) {
      for (const ExclusivityConfig& exclusivity : {ExclusivityConfig(), exclusive}) {
        SimilarityTerm fast(intrinsics, linear, 12.0, exclusivity, 0.9);
        SimilarityTerm slow(intrinsics, generic, 12.0, exclusivity, 0.9);
        fast.SetImage(image);
        slow.SetImage(image);
        std::mt19937_64 random(19);
        for (int i = 0; i < 20; ++i) {
          const Pose pose = testing::RandomPose(random);
          const Evaluation a = EvaluateWithCounters(fast, model, pose);
          const Evaluation b = EvaluateWithCounters(slow, model, pose);
          EXPECT_EQ(a.pairs, b.pairs) << i;
          EXPECT_NEAR(a.value, b.value, 1e-12 * std::abs(b.value)) << i;
          const double scale = b.gradient.cwiseAbs().maxCoeff();
          EXPECT_LE((a.gradient - b.gradient).cwiseAbs().maxCoeff(), 1e-10 * scale) << i;
        }
      }
    }
  }
}

// The soft exclusivity against a direct sum over every pair (no cutoff):
// sum_q T_q g(A_q / T_q) / E(C_I, C_I).
TEST(SimilarityTermTest, ExclusivityMatchesADirectSum) {
  const CameraIntrinsics intrinsics;
  const HandModel model = DefaultHandModel();
  const std::vector<ImageGaussian> image = ProjectedModel(model, BasePose(), intrinsics);
  const DepthSimilarityFactor factor;
  const double focal = std::sqrt(intrinsics.fx * intrinsics.fy);
  for (const double sharpness : {4.0, 2.5}) {
    ExclusivityConfig exclusivity;
    exclusivity.cap_scale = 0.5;
    exclusivity.sharpness = sharpness;
    SimilarityTerm term(intrinsics, std::make_shared<DepthSimilarityFactor>(),
                        std::numeric_limits<double>::infinity(), exclusivity);
    term.SetImage(image);
    std::mt19937_64 random(29);
    for (int i = 0; i < 5; ++i) {
      const Pose pose = i == 0 ? BasePose() : testing::RandomPose(random);
      const std::vector<PosedGaussian> gaussians =
          PoseGaussians(model, ForwardKinematics(model.skeleton, pose));
      double total = 0.0, normalization = 0.0;
      for (const ImageGaussian& q : image) {
        const double sq = q.sigma * q.sigma;
        double r = 0.0, a = 0.0;
        for (const ImageGaussian& other : image) {
          r += Overlap2d(sq, other.sigma * other.sigma, (q.center - other.center).squaredNorm());
        }
        for (const PosedGaussian& g : gaussians) {
          const double z = g.center.z();
          if (!(z > g.sigma)) continue;
          const Eigen::Vector2d uv(intrinsics.fx * g.center.x() / z + intrinsics.cx,
                                   intrinsics.fy * g.center.y() / z + intrinsics.cy);
          const double sigma_p = g.sigma * focal / z;
          double unused = 0.0;
          a += factor.Factor(g, z - g.sigma, q, &unused) *
               Overlap2d(sigma_p * sigma_p, sq, (uv - q.center).squaredNorm());
        }
        normalization += r;
        const double cap = 0.5 * r;
        total += cap * (a / cap) / std::pow(1.0 + std::pow(a / cap, sharpness), 1.0 / sharpness);
      }
      EXPECT_NEAR(Similarity(term, model, pose), total / normalization,
                  1e-12 * total / normalization)
          << sharpness << " " << i;
    }
  }
}

// Same input, same bits: the sums run in a fixed order.
TEST(SimilarityTermTest, EvaluationIsBitwiseRepeatable) {
  const CameraIntrinsics intrinsics;
  const HandModel model = DefaultHandModel();
  SimilarityTerm term(intrinsics, std::make_shared<DepthSimilarityFactor>());
  term.SetImage(ProjectedModel(model, BasePose(), intrinsics));
  SimilarityTerm copy = term;
  copy.SetImage(ProjectedModel(model, BasePose(), intrinsics));
  EXPECT_EQ(copy.normalization(), term.normalization());
  std::mt19937_64 random(23);
  for (int i = 0; i < 10; ++i) {
    const Pose pose = testing::RandomPose(random);
    const Evaluation a = EvaluateWithCounters(term, model, pose);
    const Evaluation b = EvaluateWithCounters(copy, model, pose);
    EXPECT_EQ(a.value, b.value);
    EXPECT_EQ(a.pairs, b.pairs);
    for (int dof = 0; dof < kNumDofs; ++dof) EXPECT_EQ(a.gradient[dof], b.gradient[dof]);
  }
}

// A shared image evaluates bit for bit as the term's own, for the depth and the label
// factor alike; an image built with another cutoff or exclusivity is refused.
TEST(SimilarityTermTest, SharedImageEvaluatesAsItsOwn) {
  const CameraIntrinsics intrinsics;
  const HandModel model = DefaultHandModel();
  std::vector<ImageGaussian> image = ProjectedModel(model, BasePose(), intrinsics);
  for (size_t i = 0; i < image.size(); ++i) image[i].label = static_cast<std::uint8_t>(1 + i % 3);
  SimilarityTerm depth(intrinsics, std::make_shared<DepthSimilarityFactor>());
  SimilarityTerm labels(intrinsics, std::make_shared<LabelSimilarityFactor>());
  const std::shared_ptr<const SimilarityImage> shared = depth.MakeImage(image);
  depth.SetImage(shared);
  labels.SetImage(shared);
  SimilarityTerm own_depth(intrinsics, std::make_shared<DepthSimilarityFactor>());
  SimilarityTerm own_labels(intrinsics, std::make_shared<LabelSimilarityFactor>());
  own_depth.SetImage(image);
  own_labels.SetImage(image);
  EXPECT_EQ(depth.normalization(), own_depth.normalization());
  std::mt19937_64 random(29);
  for (int i = 0; i < 5; ++i) {
    const Pose pose = testing::RandomPose(random);
    for (const auto& [a_term, b_term] : {std::pair{&depth, &own_depth}, {&labels, &own_labels}}) {
      const Evaluation a = EvaluateWithCounters(*a_term, model, pose);
      const Evaluation b = EvaluateWithCounters(*b_term, model, pose);
      EXPECT_EQ(a.value, b.value);
      EXPECT_EQ(a.pairs, b.pairs);
      for (int dof = 0; dof < kNumDofs; ++dof) EXPECT_EQ(a.gradient[dof], b.gradient[dof]);
    }
  }
  SimilarityTerm other_cutoff(intrinsics, std::make_shared<DepthSimilarityFactor>(), 8.0);
  EXPECT_THROW(other_cutoff.SetImage(shared), std::invalid_argument);
  ExclusivityConfig exclusive;
  exclusive.cap_scale = 0.5;
  SimilarityTerm other_exclusivity(intrinsics, std::make_shared<DepthSimilarityFactor>(), 12.0,
                                   exclusive);
  EXPECT_THROW(other_exclusivity.SetImage(shared), std::invalid_argument);
  EXPECT_THROW(depth.SetImage(std::shared_ptr<const SimilarityImage>()), std::invalid_argument);
}

// A lattice table row: exp within 1e-13 inside the reach (the recurrence's rounding),
// zeros beyond it, whatever the start, step and width.
TEST(GaussianRowTest, MatchesExpWithinTheReachAndIsZeroBeyond) {
  std::vector<double> row(400 + internal::kGaussianRowPadding);
  for (const double step : {1.0, 2.0, 16.0}) {
    for (const double centre : {-30.3, 0.0, 17.25, 150.7}) {
      for (const double a : {0.004, 0.04, 0.5}) {
        const double reach = std::sqrt(12.0 / a);
        const int first = 3, n = 200;
        internal::FillGaussianRow(centre, -2.5, step, first, n, a, reach, row.data());
        for (int k = 0; k < n; ++k) {
          const double d = centre - (-2.5 + step * (first + k));
          if (std::abs(d) <= reach) {
            EXPECT_NEAR(row[k], std::exp(-a * d * d), 1e-13 * std::exp(-a * d * d)) << k;
          } else if (std::abs(d) > reach + 2.0 * step) {
            EXPECT_EQ(row[k], 0.0) << k;
          }
        }
      }
    }
  }
}

TEST(SimilarityTermTest, EmptyImageGivesZeroAndBadIntrinsicsAreRefused) {
  const HandModel model = DefaultHandModel();
  SimilarityTerm term(CameraIntrinsics(), std::make_shared<DepthSimilarityFactor>());
  term.SetImage(std::vector<ImageGaussian>());
  EXPECT_EQ(Similarity(term, model, BasePose()), 0.0);
  CameraIntrinsics bad;
  bad.fx = 0.0;
  EXPECT_THROW(SimilarityTerm(bad, std::make_shared<DepthSimilarityFactor>()),
               std::invalid_argument);
}

}  // namespace
}  // namespace handloop::tracker

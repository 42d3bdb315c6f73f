// Every energy term's analytic gradient against central finite differences, and the
// full energy's, at 100 random poses within the limits.
#include "tracker/energy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <random>

#include "tests/tracker/energy_test_scenes.h"

namespace handloop::tracker {
namespace {

using testing::BasePose;
using testing::ProjectedModel;
using testing::RandomPose;

constexpr int kPoses = 100;
constexpr double kRelativeTolerance = 1e-4;

// Central differences with steps small against the energy's features (1e-3 mm,
// 1e-6 rad) and large against rounding. E_sim's depth factor has kinks (|d_p - d_q|,
// and its support edge); where one lies inside a DOF's stencil the one-sided
// differences disagree and that DOF is marked, not compared.
struct NumericResult {
  PoseGradient gradient;
  PoseGradient one_sided_gap;  // |forward - backward| difference quotients
};

NumericResult NumericGradient(const std::function<double(const Pose&)>& value, const Pose& pose) {
  NumericResult result;
  const double center = value(pose);
  for (int dof = 0; dof < kNumDofs; ++dof) {
    const double step = IsTranslation(dof) ? 1e-3 : 1e-6;
    Pose plus = pose, minus = pose;
    plus[dof] += step;
    minus[dof] -= step;
    const double above = value(plus), below = value(minus);
    result.gradient[dof] = (above - below) / (2.0 * step);
    result.one_sided_gap[dof] = std::abs((above - center) / step - (center - below) / step);
  }
  return result;
}

// Relative error per DOF, against the larger of the DOF's own derivative and 1e-3
// of the largest one (DOFs with no influence have a zero derivative).
void ExpectGradientsMatch(const PoseGradient& analytic, const NumericResult& numeric_result,
                          const std::string& what, int* checked, int* kinks) {
  const PoseGradient& numeric = numeric_result.gradient;
  const double largest = numeric.cwiseAbs().maxCoeff();
  if (largest == 0.0) {
    EXPECT_EQ(analytic.cwiseAbs().maxCoeff(), 0.0) << what;
    return;
  }
  for (int dof = 0; dof < kNumDofs; ++dof) {
    const double scale = std::max(std::abs(numeric[dof]), 1e-3 * largest);
    // A smooth function's one-sided quotients differ by about step * |f''|, below
    // this; a kink in the stencil makes them differ by its slope change, and the
    // central difference then errs by half of it: any kink large enough to fail the
    // comparison is caught here.
    if (numeric_result.one_sided_gap[dof] > 2.0 * kRelativeTolerance * scale) {
      ++*kinks;
      continue;
    }
    EXPECT_LT(std::abs(analytic[dof] - numeric[dof]) / scale, kRelativeTolerance)
        << what << ", DOF " << GetDofInfo(dof).name << ": analytic " << analytic[dof]
        << ", numeric " << numeric[dof];
    ++*checked;
  }
}

// Kinks are rare: a depth difference within a stencil (1e-3 mm) of 0 or 2 sigma_h.
void ExpectFewKinks(int checked, int kinks, const std::string& what) {
  EXPECT_LT(kinks, (checked + kinks) / 50) << what << ": " << kinks << " of " << checked + kinks;
}

class EnergyGradientTest : public ::testing::Test {
 protected:
  EnergyGradientTest()
      : model_(DefaultHandModel()),
        image_(ProjectedModel(model_, BasePose(), intrinsics_)),
        factor_(std::make_shared<DepthSimilarityFactor>()) {}

  // value(pose) and gradient of one term, through an EnergyState like Energy builds.
  void CheckTerm(const EnergyTerm& term, const std::string& name) {
    std::mt19937_64 random(7);
    int checked = 0, nonzero = 0, kinks = 0;
    for (int i = 0; i < kPoses; ++i) {
      const Pose pose = RandomPose(random);
      const auto value = [&](const Pose& p) { return Evaluate(term, p, nullptr); };
      PoseGradient analytic = PoseGradient::Zero();
      Evaluate(term, pose, &analytic);
      nonzero += analytic.cwiseAbs().maxCoeff() > 0.0;
      ExpectGradientsMatch(analytic, NumericGradient(value, pose),
                           name + " pose " + std::to_string(i), &checked, &kinks);
    }
    EXPECT_GT(checked, 0) << name;
    ExpectFewKinks(checked, kinks, name);
    EXPECT_GT(nonzero, kPoses / 4) << name << ": the gradient is rarely non-zero";
  }

  double Evaluate(const EnergyTerm& term, const Pose& pose, PoseGradient* gradient) {
    return testing::EvaluateTerm(term, model_, pose, gradient);
  }

  CameraIntrinsics intrinsics_;
  HandModel model_;
  std::vector<ImageGaussian> image_;
  std::shared_ptr<const SimilarityFactor> factor_;
};

TEST_F(EnergyGradientTest, Similarity) {
  // Every pair, so the value is smooth wherever the depth factor is.
  SimilarityTerm term(intrinsics_, factor_, std::numeric_limits<double>::infinity());
  term.SetImage(image_);
  CheckTerm(term, "E_sim");
}

TEST_F(EnergyGradientTest, SimilarityWithTheDefaultCutoff) {
  SimilarityTerm term(intrinsics_, factor_);
  term.SetImage(image_);
  CheckTerm(term, "E_sim (cutoff)");
}

TEST_F(EnergyGradientTest, SimilarityWithExclusivity) {
  ExclusivityConfig exclusivity;
  exclusivity.cap_scale = 0.5;
  SimilarityTerm term(intrinsics_, factor_, std::numeric_limits<double>::infinity(), exclusivity,
                      0.8);
  term.SetImage(image_);
  CheckTerm(term, "E_sim (exclusivity)");
  exclusivity.sharpness = 2.5;  // the general power, not the n = 4 special case
  SimilarityTerm general(intrinsics_, factor_, 12.0, exclusivity);
  general.SetImage(image_);
  CheckTerm(general, "E_sim (exclusivity, n 2.5, cutoff)");
}

// The detection-guided E_sim (section 4.3): the label factor, the image labelled as
// the model's own parts, so that most pairs count.
TEST_F(EnergyGradientTest, SimilarityWithTheLabelFactor) {
  std::vector<ImageGaussian> labelled = image_;
  for (size_t i = 0; i < labelled.size(); ++i) labelled[i].label = model_.gaussians[i].label;
  SimilarityTerm term(intrinsics_, std::make_shared<LabelSimilarityFactor>(),
                      std::numeric_limits<double>::infinity());
  term.SetImage(labelled);
  CheckTerm(term, "E_sim (labels)");
  SimilarityTerm cut(intrinsics_, std::make_shared<LabelSimilarityFactor>());
  cut.SetImage(labelled);
  CheckTerm(cut, "E_sim (labels, cutoff)");
}

TEST_F(EnergyGradientTest, SimilarityWithSurfaceDepthScale) {
  SimilarityTerm term(intrinsics_, factor_, 12.0, ExclusivityConfig(), 0.8);
  term.SetImage(image_);
  CheckTerm(term, "E_sim (d_p = z - 0.8 sigma)");
}

TEST_F(EnergyGradientTest, Collision) { CheckTerm(CollisionTerm(model_), "E_col"); }

TEST_F(EnergyGradientTest, CollisionOnShrunkenSigmas) {
  CheckTerm(CollisionTerm(model_, 0.7), "E_col (0.7 sigma)");
}

TEST_F(EnergyGradientTest, CollisionBeyondContact) {
  CheckTerm(CollisionTerm(model_, 1.0, 1.0), "E_col (contact 1)");
  CheckTerm(CollisionTerm(model_, 0.7, 0.8), "E_col (0.7 sigma, contact 0.8)");
  CheckTerm(CollisionTerm(model_, 1.0, 1.0, 0.7), "E_col (contact 1, thumb 0.7)");
}

TEST_F(EnergyGradientTest, JointLimits) {
  // Outside the limits too: random poses widened by half a range each way.
  JointLimitTerm term;
  std::mt19937_64 random(11);
  int checked = 0, kinks = 0;
  for (int i = 0; i < kPoses; ++i) {
    Pose pose = RandomPose(random);
    for (int dof = 6; dof < kNumDofs; ++dof) {
      const DofInfo& info = GetDofInfo(dof);
      pose[dof] = info.lower + (pose[dof] - info.lower) * 2.0 - 0.5 * (info.upper - info.lower);
    }
    PoseGradient analytic = PoseGradient::Zero();
    Evaluate(term, pose, &analytic);
    const auto value = [&](const Pose& p) { return Evaluate(term, p, nullptr); };
    ExpectGradientsMatch(analytic, NumericGradient(value, pose), "E_lim", &checked, &kinks);
  }
  ExpectFewKinks(checked, kinks, "E_lim");
}

TEST_F(EnergyGradientTest, JointCoupling) { CheckTerm(JointCouplingTerm(), "E_cpl"); }

TEST_F(EnergyGradientTest, AbductionFlexion) {
  CheckTerm(AbductionFlexionTerm(), "E_abf");
  CheckTerm(AbductionFlexionTerm(0.5), "E_abf (c 0.5)");
}

TEST(AbductionFlexionTermTest, ZeroWithinTheLimitAndTightInFlexion) {
  const HandModel model = DefaultHandModel();
  Pose pose = Pose::Zero();
  pose[kRingMcpAbd] = 25.0 * M_PI / 180.0;  // straight finger: within 30 degrees
  EXPECT_EQ(testing::EvaluateTerm(AbductionFlexionTerm(), model, pose, nullptr), 0.0);
  pose[kRingMcpFlex] = M_PI / 2.0;  // bent 90 degrees: the limit is 6 degrees
  const double excess = 19.0 * M_PI / 180.0;
  EXPECT_NEAR(testing::EvaluateTerm(AbductionFlexionTerm(), model, pose, nullptr), excess * excess,
              1e-12);
  pose[kRingMcpAbd] = -pose[kRingMcpAbd];  // symmetric
  EXPECT_NEAR(testing::EvaluateTerm(AbductionFlexionTerm(), model, pose, nullptr), excess * excess,
              1e-12);
}

TEST(EnergyOptionsTest, BadOptionsAreRefused) {
  const HandModel model = DefaultHandModel();
  const auto factor = std::make_shared<DepthSimilarityFactor>();
  EnergyOptions options;
  options.collision_sigma_scale = 0.0;
  EXPECT_THROW(Energy(model, CameraIntrinsics(), factor, {}, 12.0, options), std::invalid_argument);
  options = EnergyOptions();
  options.collision_contact = -1.0;
  EXPECT_THROW(Energy(model, CameraIntrinsics(), factor, {}, 12.0, options), std::invalid_argument);
  options = EnergyOptions();
  options.collision_thumb_contact_scale = 0.0;
  EXPECT_THROW(Energy(model, CameraIntrinsics(), factor, {}, 12.0, options), std::invalid_argument);
  options = EnergyOptions();
  options.exclusivity.sharpness = 0.0;
  EXPECT_THROW(Energy(model, CameraIntrinsics(), factor, {}, 12.0, options), std::invalid_argument);
}

TEST_F(EnergyGradientTest, Smoothness) {
  SmoothnessTerm term;
  std::mt19937_64 random(13);
  term.SetHistory(RandomPose(random), RandomPose(random));
  CheckTerm(term, "E_smo");
}

TEST_F(EnergyGradientTest, FullEnergy) {
  Energy energy(model_, intrinsics_, factor_, EnergyWeights(),
                std::numeric_limits<double>::infinity());
  energy.SetImage(image_);
  std::mt19937_64 random(17);
  energy.smoothness().SetHistory(RandomPose(random), RandomPose(random));
  int checked = 0, kinks = 0;
  for (int i = 0; i < kPoses; ++i) {
    const Pose pose = RandomPose(random);
    PoseGradient analytic;
    energy.Evaluate(pose, &analytic);
    const auto value = [&](const Pose& p) { return energy.Evaluate(p, nullptr); };
    ExpectGradientsMatch(analytic, NumericGradient(value, pose), "E", &checked, &kinks);
  }
  ExpectFewKinks(checked, kinks, "E");
  EXPECT_GT(energy.counters().gaussian_pairs, 0);
}

// Every option of the anatomical energy on at once (convergence_test.cc's settings).
TEST_F(EnergyGradientTest, FullAnatomicalEnergy) {
  const EnergySettings settings = AnatomicalEnergy();
  Energy energy(model_, intrinsics_, factor_, settings.weights,
                std::numeric_limits<double>::infinity(), settings.options);
  energy.SetImage(image_);
  std::mt19937_64 random(19);
  energy.smoothness().SetHistory(RandomPose(random), RandomPose(random));
  int checked = 0, kinks = 0;
  for (int i = 0; i < kPoses; ++i) {
    const Pose pose = RandomPose(random);
    PoseGradient analytic;
    EnergyParts parts;
    energy.Evaluate(pose, &analytic, &parts);
    EXPECT_NEAR(parts.total,
                parts.similarity - 5.0 * parts.collision - 0.2 * parts.limits - parts.smoothness -
                    0.3 * parts.coupling - 0.3 * parts.abduction_flexion,
                1e-12);
    const auto value = [&](const Pose& p) { return energy.Evaluate(p, nullptr); };
    ExpectGradientsMatch(analytic, NumericGradient(value, pose), "E (anatomical)", &checked,
                         &kinks);
  }
  ExpectFewKinks(checked, kinks, "E (anatomical)");
}

}  // namespace
}  // namespace handloop::tracker

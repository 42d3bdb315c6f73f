#include "tracker/similarity_term.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "tests/tracker/energy_test_scenes.h"
#include "tracker/energy.h"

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

TEST(SimilarityTermTest, EmptyImageGivesZeroAndBadIntrinsicsAreRefused) {
  const HandModel model = DefaultHandModel();
  SimilarityTerm term(CameraIntrinsics(), std::make_shared<DepthSimilarityFactor>());
  term.SetImage({});
  EXPECT_EQ(Similarity(term, model, BasePose()), 0.0);
  CameraIntrinsics bad;
  bad.fx = 0.0;
  EXPECT_THROW(SimilarityTerm(bad, std::make_shared<DepthSimilarityFactor>()),
               std::invalid_argument);
}

}  // namespace
}  // namespace handloop::tracker

#include "tracker/energy.h"

namespace handloop::tracker {

Energy::Energy(const HandModel& model, const CameraIntrinsics& intrinsics,
               std::shared_ptr<const SimilarityFactor> factor, const EnergyWeights& weights,
               double exponent_cutoff)
    : model_(model),
      weights_(weights),
      similarity_(intrinsics, std::move(factor), exponent_cutoff),
      collision_(model) {}

double Energy::Evaluate(const Pose& pose, PoseGradient* gradient, EnergyParts* parts) {
  const PosedSkeleton posed = ForwardKinematics(model_.skeleton, pose);
  const std::vector<PosedGaussian> gaussians = PoseGaussians(model_, posed);
  EnergyState state;
  state.pose = &pose;
  state.model = &model_;
  state.posed = &posed;
  state.gaussians = &gaussians;
  ++counters_.evaluations;

  // Each term's gradient separately, then weighted: the same sums in the same order
  // every time.
  PoseGradient term_gradient;
  PoseGradient* term = gradient ? &term_gradient : nullptr;
  if (gradient) gradient->setZero();
  const auto evaluate = [&](const EnergyTerm& energy_term, double weight) {
    if (term) term->setZero();
    const double value = energy_term.Evaluate(state, term, &counters_);
    if (gradient) *gradient += weight * *term;
    return value;
  };
  EnergyParts values;
  values.similarity = evaluate(similarity_, 1.0);
  values.collision = evaluate(collision_, -weights_.collision);
  values.limits = evaluate(limits_, -weights_.limits);
  values.smoothness = evaluate(smoothness_, -weights_.smoothness);
  values.total = values.similarity - weights_.collision * values.collision -
                 weights_.limits * values.limits - weights_.smoothness * values.smoothness;
  if (parts) *parts = values;
  return values.total;
}

}  // namespace handloop::tracker

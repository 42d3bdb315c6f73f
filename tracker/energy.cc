#include "tracker/energy.h"

namespace handloop::tracker {

Energy::Energy(const HandModel& model, const CameraIntrinsics& intrinsics,
               std::shared_ptr<const SimilarityFactor> factor, const EnergyWeights& weights,
               double exponent_cutoff, const EnergyOptions& options)
    : model_(model),
      weights_(weights),
      options_(options),
      similarity_(intrinsics, std::move(factor), exponent_cutoff, options.exclusivity,
                  options.surface_depth_scale),
      collision_(model, options.collision_sigma_scale, options.collision_contact,
                 options.collision_thumb_contact_scale),
      coupling_(options.coupling_ratio),
      abduction_flexion_(options.abduction_reduction) {}

void Energy::SetModel(const HandModel& model) {
  model_ = model;
  collision_ = CollisionTerm(model, options_.collision_sigma_scale, options_.collision_contact,
                             options_.collision_thumb_contact_scale);
}

EnergySettings PaperEnergy() { return EnergySettings(); }

EnergySettings AnatomicalEnergy() {
  EnergySettings settings;
  settings.weights.collision = 5.0;
  settings.weights.coupling = 0.3;
  settings.weights.abduction_flexion = 0.3;
  settings.options.exclusivity.cap_scale = 0.5;
  settings.options.exclusivity.sharpness = 4.0;
  settings.options.collision_contact = 1.0;
  settings.options.collision_thumb_contact_scale = 1.0;
  settings.options.collision_sigma_scale = 1.0;
  settings.options.surface_depth_scale = 1.0;
  return settings;
}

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
  values.coupling = evaluate(coupling_, -weights_.coupling);
  values.abduction_flexion = evaluate(abduction_flexion_, -weights_.abduction_flexion);
  values.total = values.similarity - weights_.collision * values.collision -
                 weights_.limits * values.limits - weights_.smoothness * values.smoothness -
                 weights_.coupling * values.coupling -
                 weights_.abduction_flexion * values.abduction_flexion;
  if (parts) *parts = values;
  return values.total;
}

}  // namespace handloop::tracker

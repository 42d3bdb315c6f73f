#include "tracker/optimizer.h"

#include <cmath>
#include <stdexcept>

namespace handloop::tracker {

void ValidateOptimizerConfig(const OptimizerConfig& config) {
  if (config.iterations < 0) throw std::invalid_argument("optimizer: iterations < 0");
  if (!(config.translation_step_mm > 0.0) || !(config.global_rotation_step > 0.0) ||
      !(config.joint_step > 0.0)) {
    throw std::invalid_argument("optimizer: steps must be > 0");
  }
  if (!(config.grow >= 1.0) || !(config.shrink > 0.0 && config.shrink < 1.0)) {
    throw std::invalid_argument("optimizer: need grow >= 1 and 0 < shrink < 1");
  }
}

OptimizerResult MaximizeEnergy(Energy& energy, const Pose& start, const OptimizerConfig& config) {
  ValidateOptimizerConfig(config);
  Pose steps;
  for (int dof = 0; dof < kNumDofs; ++dof) {
    steps[dof] = IsTranslation(dof)    ? config.translation_step_mm
                 : dof < kThumbCmcFlex ? config.global_rotation_step
                                       : config.joint_step;
  }
  OptimizerResult best;
  best.pose = start;
  Pose pose = start;
  PoseGradient gradient, previous = PoseGradient::Zero();
  for (int iteration = 0; iteration < config.iterations; ++iteration) {
    const double value = energy.Evaluate(pose, &gradient);
    ++best.iterations;
    if (iteration == 0 || value > best.energy) {
      best.energy = value;
      best.pose = pose;
    }
    for (int dof = 0; dof < kNumDofs; ++dof) {
      const double g = gradient[dof];
      if (!std::isfinite(g) || g == 0.0) continue;
      if (previous[dof] * g < 0.0) {
        steps[dof] *= config.shrink;
      } else if (previous[dof] * g > 0.0) {
        steps[dof] *= config.grow;
      }
      pose[dof] += g > 0.0 ? steps[dof] : -steps[dof];
    }
    previous = gradient;
  }
  // The last step's pose, which no iteration evaluated yet.
  if (config.iterations > 0) {
    const double value = energy.Evaluate(pose, nullptr);
    if (value > best.energy) {
      best.energy = value;
      best.pose = pose;
    }
  } else {
    best.energy = energy.Evaluate(pose, nullptr);
  }
  return best;
}

}  // namespace handloop::tracker

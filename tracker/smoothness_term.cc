#include "tracker/smoothness_term.h"

#include <stdexcept>

namespace handloop::tracker {

SmoothnessTerm::SmoothnessTerm(double mm_per_radian) : mm_per_radian_(mm_per_radian) {
  if (!(mm_per_radian > 0.0)) throw std::invalid_argument("SmoothnessTerm: mm_per_radian <= 0");
}

void SmoothnessTerm::SetHistory(const Pose& previous, const Pose& before_previous) {
  previous_ = previous;
  before_previous_ = before_previous;
  has_history_ = true;
}

double SmoothnessTerm::Evaluate(const EnergyState& state, PoseGradient* gradient,
                                EnergyCounters* /*counters*/) const {
  if (!has_history_) return 0.0;
  double sum = 0.0;
  for (int dof = 0; dof < kNumDofs; ++dof) {
    const double scale = IsTranslation(dof) ? 1.0 / mm_per_radian_ : 1.0;
    const double residual =
        scale * (0.5 * (before_previous_[dof] + (*state.pose)[dof]) - previous_[dof]);
    sum += residual * residual;
    if (gradient) (*gradient)[dof] += residual * scale;  // 2 * residual * 0.5 * scale
  }
  return sum;
}

}  // namespace handloop::tracker

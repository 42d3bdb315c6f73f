#include "tracker/joint_coupling_term.h"

namespace handloop::tracker {

double JointCouplingTerm::Evaluate(const EnergyState& state, PoseGradient* gradient,
                                   EnergyCounters* /*counters*/) const {
  const Pose& pose = *state.pose;
  double sum = 0.0;
  for (const auto& [pip, dip] :
       {std::pair{kIndexPipFlex, kIndexDipFlex}, std::pair{kMiddlePipFlex, kMiddleDipFlex},
        std::pair{kRingPipFlex, kRingDipFlex}, std::pair{kPinkyPipFlex, kPinkyDipFlex}}) {
    const double residual = pose[dip] - ratio_ * pose[pip];
    sum += residual * residual;
    if (gradient) {
      (*gradient)[dip] += 2.0 * residual;
      (*gradient)[pip] -= 2.0 * ratio_ * residual;
    }
  }
  return sum;
}

}  // namespace handloop::tracker

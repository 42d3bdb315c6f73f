#include "tracker/joint_limit_term.h"

namespace handloop::tracker {

double JointLimitTerm::Evaluate(const EnergyState& state, PoseGradient* gradient,
                                EnergyCounters* /*counters*/) const {
  double sum = 0.0;
  for (int dof = 0; dof < kNumDofs; ++dof) {
    const DofInfo& info = GetDofInfo(dof);
    const double value = (*state.pose)[dof];
    const double excess = value < info.lower   ? value - info.lower
                          : value > info.upper ? value - info.upper
                                               : 0.0;
    sum += excess * excess;
    if (gradient) (*gradient)[dof] += 2.0 * excess;
  }
  return sum;
}

}  // namespace handloop::tracker

// E_lim, the soft joint-limit penalty (paper equation 8): the squared distance of each
// joint angle outside its anatomical range (tracker/pose.h) to that range. The global
// DOFs have no limits.
#ifndef HANDLOOP_TRACKER_JOINT_LIMIT_TERM_H_
#define HANDLOOP_TRACKER_JOINT_LIMIT_TERM_H_

#include "tracker/energy_term.h"

namespace handloop::tracker {

class JointLimitTerm : public EnergyTerm {
 public:
  double Evaluate(const EnergyState& state, PoseGradient* gradient,
                  EnergyCounters* counters) const override;
};

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_JOINT_LIMIT_TERM_H_

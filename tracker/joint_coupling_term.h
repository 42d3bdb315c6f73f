// E_cpl, a soft anatomical coupling of each finger's distal to its middle joint: a
// finger's DIP flexion follows its PIP flexion at about two thirds (the tendons of the
// flexor digitorum profundus; Rijpkema and Girard 1991, Lee and Kunii 1995):
//   E_cpl = sum_{index..pinky} (theta_dip - ratio theta_pip)^2   (radians^2).
// Depth cannot see a distal phalanx tucked behind its knuckles (a fist, a point's
// curled fingers), so without a prior that DOF drifts freely; the coupling ties it to
// the visible middle phalanx. Not in the paper.
#ifndef HANDLOOP_TRACKER_JOINT_COUPLING_TERM_H_
#define HANDLOOP_TRACKER_JOINT_COUPLING_TERM_H_

#include "tracker/energy_term.h"

namespace handloop::tracker {

class JointCouplingTerm : public EnergyTerm {
 public:
  explicit JointCouplingTerm(double ratio = 2.0 / 3.0) : ratio_(ratio) {}

  double Evaluate(const EnergyState& state, PoseGradient* gradient,
                  EnergyCounters* counters) const override;

 private:
  double ratio_;
};

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_JOINT_COUPLING_TERM_H_

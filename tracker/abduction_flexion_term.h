// E_abf, a flexion-dependent limit on each finger's MCP abduction: the collateral
// ligaments of the metacarpophalangeal joints run eccentric to the metacarpal head's
// cam-shaped profile, slack in extension and taut in flexion, so a finger spreads about
// +-30 degrees when straight and hardly at all when its knuckle is bent 90 degrees
// (Kapandji, The Physiology of the Joints vol. 1; Lee and Kunii 1995 model the same
// dependency). With the MCP flexion f and the abduction a (radians),
//   L(f) = L0 (1 - c s(f)),  s(f) = sin^2(f) for 0 <= f <= pi/2, 0 below, 1 above,
//   E_abf = sum_{index..pinky} max(0, |a| - L(f))^2,
// L0 the abduction limit of the DOF table (30 degrees) and c the share of it flexion
// takes away. Inside the limit it is zero (no bias on any pose within it). Depth alone
// leaves a curled finger's abduction almost free (a fist's fingers swing sideways
// behind their knuckles for nothing): this tightens that direction. Not in the paper.
#ifndef HANDLOOP_TRACKER_ABDUCTION_FLEXION_TERM_H_
#define HANDLOOP_TRACKER_ABDUCTION_FLEXION_TERM_H_

#include "tracker/energy_term.h"

namespace handloop::tracker {

class AbductionFlexionTerm : public EnergyTerm {
 public:
  // reduction: c above, in [0, 1).
  explicit AbductionFlexionTerm(double reduction = 0.8) : reduction_(reduction) {}

  double Evaluate(const EnergyState& state, PoseGradient* gradient,
                  EnergyCounters* counters) const override;

 private:
  double reduction_;
};

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_ABDUCTION_FLEXION_TERM_H_

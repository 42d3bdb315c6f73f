// E_col, the collision penalty (paper equation 7): the 3D overlap of model Gaussians
// on different fingers or parts,
//   E_col = 1 / E(C_h, C_h) * sum_p sum_{q > p} D_pq.
// Deviations from the paper, both to keep the term about collisions:
// - pairs on the same joint or on a joint and its parent are left out: they overlap
//   by design (one phalanx's Gaussians chain into the next);
// - E(C_h, C_h) is evaluated once, for the model at rest, so the normalization is a
//   constant of the model rather than a second function of the pose.
#ifndef HANDLOOP_TRACKER_COLLISION_TERM_H_
#define HANDLOOP_TRACKER_COLLISION_TERM_H_

#include <utility>
#include <vector>

#include "tracker/energy_term.h"

namespace handloop::tracker {

class CollisionTerm : public EnergyTerm {
 public:
  explicit CollisionTerm(const HandModel& model);

  double Evaluate(const EnergyState& state, PoseGradient* gradient,
                  EnergyCounters* counters) const override;

  const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }
  double normalization() const { return normalization_; }

 private:
  std::vector<std::pair<int, int>> pairs_;  // Gaussian indices p < q that may collide
  double normalization_ = 1.0;
};

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_COLLISION_TERM_H_

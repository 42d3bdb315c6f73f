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
  // sigma_scale: the Gaussians' sigmas in the overlaps, as a multiple of the model's.
  // contact: when positive, a pair counts only its overlap in excess of the overlap the
  // two spheres have at centre distance contact (r_p + r_q) (r the model sigmas, the
  // spheres' radii): max(0, D_pq - D_pq(contact (r_p + r_q))). Spheres touching
  // (contact 1), or pressed into each other by up to 1 - contact of their radii, cost
  // nothing: skin touches skin in a fist (tips on the palm, the thumb over the middle
  // phalanges, fingers side by side), and a Gaussian's tails overlap well before its
  // sphere touches. 0: the paper's plain overlap. Not in the paper.
  // thumb_contact_scale: pairs of a thumb Gaussian and a finger Gaussian use contact
  // times this instead: a thumb pressing on the fingers (fist, grasp) flattens its pulp
  // and theirs further than skin elsewhere (measured on the simulator's fist: its mesh
  // sinks the thumb 7 mm into the middle finger's distal phalanx, so plain contact
  // penalizes the true pose and pushes the middle knuckle open by 18 degrees).
  // Throws std::invalid_argument unless sigma_scale > 0, contact >= 0 and
  // thumb_contact_scale > 0.
  explicit CollisionTerm(const HandModel& model, double sigma_scale = 1.0, double contact = 0.0,
                         double thumb_contact_scale = 1.0);

  double Evaluate(const EnergyState& state, PoseGradient* gradient,
                  EnergyCounters* counters) const override;

  const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }
  double normalization() const { return normalization_; }

 private:
  std::vector<std::pair<int, int>> pairs_;  // Gaussian indices p < q that may collide
  double normalization_ = 1.0;
  double sigma_scale_squared_ = 1.0;
  std::vector<double> allowed_;  // per pair: D_pq at contact (0 without contact)
};

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_COLLISION_TERM_H_

// One term of the tracker's energy (paper equation 2): a value and its analytic
// gradient in the 26 pose DOFs. One class per term (tracker/*_term.h); tracker/energy.h
// combines them.
#ifndef HANDLOOP_TRACKER_ENERGY_TERM_H_
#define HANDLOOP_TRACKER_ENERGY_TERM_H_

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "tracker/hand_model.h"
#include "tracker/kinematics.h"
#include "tracker/pose.h"

namespace handloop::tracker {

// Everything a term may read at one pose, computed once per evaluation.
struct EnergyState {
  const Pose* pose = nullptr;
  const HandModel* model = nullptr;
  const PosedSkeleton* posed = nullptr;
  const std::vector<PosedGaussian>* gaussians = nullptr;  // model order, camera frame
};

// Deterministic work counters, summed over evaluations.
struct EnergyCounters {
  std::int64_t evaluations = 0;
  std::int64_t gaussian_pairs = 0;  // pairs whose overlap was evaluated
};

class EnergyTerm {
 public:
  virtual ~EnergyTerm() = default;
  // The term's value at state; when gradient is not null, adds d value / d pose to it.
  // Counts its work into counters when not null. Never throws on finite input.
  virtual double Evaluate(const EnergyState& state, PoseGradient* gradient,
                          EnergyCounters* counters) const = 0;
};

// Adds sum over Gaussians h of J_h^T d_value_d_centres[h] to gradient: the chain rule
// from Gaussian centres (camera frame) through forward kinematics.
void AddCentreGradients(const EnergyState& state,
                        const std::vector<Eigen::Vector3d>& d_value_d_centres,
                        PoseGradient* gradient);

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_ENERGY_TERM_H_

// Gradient ascent on the energy with an adaptive step length per DOF, in the spirit of
// Stoll et al. 2011 (the paper's reference 24): every iteration moves each DOF by its
// own step in the direction of its derivative; a DOF whose derivative keeps its sign
// lengthens its step, one whose derivative flips (it overshot) shortens it. Steps
// start per kind of DOF (mm for translations, radians otherwise), so the millimetre
// and radian DOFs move at comparable rates whatever their derivatives' scales. The
// best pose evaluated is the result: the energy never gets worse than the start.
#ifndef HANDLOOP_TRACKER_OPTIMIZER_H_
#define HANDLOOP_TRACKER_OPTIMIZER_H_

#include "tracker/energy.h"
#include "tracker/pose.h"

namespace handloop::tracker {

struct OptimizerConfig {
  int iterations = 10;                 // gradient evaluations per optimization
  double translation_step_mm = 2.0;    // first step of each DOF kind
  double global_rotation_step = 0.03;  // rad
  double joint_step = 0.08;            // rad
  double grow = 1.2;                   // step factor while a derivative keeps its sign
  double shrink = 0.5;                 // step factor when it flips
};

struct OptimizerResult {
  Pose pose = Pose::Zero();
  double energy = 0.0;
  int iterations = 0;  // gradient evaluations made
};

// Throws std::invalid_argument for a config out of range (iterations < 0, steps <= 0,
// grow < 1, shrink outside (0, 1)).
void ValidateOptimizerConfig(const OptimizerConfig& config);

OptimizerResult MaximizeEnergy(Energy& energy, const Pose& start, const OptimizerConfig& config);

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_OPTIMIZER_H_

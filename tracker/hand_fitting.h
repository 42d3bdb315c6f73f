// Per-user hand model (paper section 6): the default model scaled by hand length,
// width and Gaussian sigma, the scales found by a greedy search over a fixed grid
// each, maximizing equation 2 summed over the first frames of a sequence.
#ifndef HANDLOOP_TRACKER_HAND_FITTING_H_
#define HANDLOOP_TRACKER_HAND_FITTING_H_

#include <vector>

#include "tracker/camera.h"
#include "tracker/depth_gaussians.h"
#include "tracker/energy.h"
#include "tracker/optimizer.h"
#include "tracker/tracker_config.h"

namespace handloop::tracker {

// One frame the fit scores: its Gaussians and the pose tracked on it.
struct HandFitFrame {
  std::vector<ImageGaussian> image;
  Pose pose = Pose::Zero();
};

struct HandFitResult {
  HandScales scales;
  HandModel model;
  double energy = 0.0;           // the summed energy at the chosen scales
  std::vector<Pose> poses;       // each frame's pose re-optimized for the chosen model
  int candidates = 0;            // scale triples scored
  std::int64_t evaluations = 0;  // energy evaluations
};

struct HandFitScore {
  double score = 0.0;
  std::vector<Pose> poses;  // each frame's re-optimized pose
  std::int64_t evaluations = 0;
};

// The score of one scale triple (see FitHandScales).
HandFitScore ScoreHandScales(const HandModel& base, const HandScales& scales,
                             const CameraIntrinsics& intrinsics,
                             const std::vector<HandFitFrame>& frames, const HandFitConfig& config,
                             const EnergySettings& settings, double exponent_cutoff,
                             const OptimizerConfig& optimizer);

// Greedy coordinate search: config.rounds passes over (length, width, sigma); each
// scale in turn tries config.steps values evenly spaced in [min_scale, max_scale]
// with the other two fixed, and keeps the best (the current value on ties). A
// candidate's score sums over frames, after config.pose_iterations optimizer
// iterations from each frame's pose (the pose moves with the model), equation 2 with
// one change: E_sim's normalization E(C_I, C_I) becomes the symmetric
// (E(C_I, C_I) + E(C_p, C_p)) / 2 (a Dice-like score). Plain equation 2 rewards model
// mass wherever it overlaps data and charges nothing for mass outside it, so it picks
// the smallest skeleton with the largest Gaussians (measured: length 0.8, sigma 1.2 at
// the range's ends for both a small and a large hand). Deterministic. Throws
// std::invalid_argument for no frames or a config out of range.
HandFitResult FitHandScales(const HandModel& base, const CameraIntrinsics& intrinsics,
                            const std::vector<HandFitFrame>& frames, const HandFitConfig& config,
                            const EnergySettings& settings, double exponent_cutoff,
                            const OptimizerConfig& optimizer);

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_HAND_FITTING_H_

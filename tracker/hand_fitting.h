// Per-user hand model (paper section 6): the default model scaled by hand length,
// width and Gaussian sigma, the scales found by a greedy search over a fixed grid
// each, maximizing a normalized form of equation 2 summed over the first frames of a
// sequence.
#ifndef HANDLOOP_TRACKER_HAND_FITTING_H_
#define HANDLOOP_TRACKER_HAND_FITTING_H_

#include <optional>
#include <vector>

#include "tracker/camera.h"
#include "tracker/depth_gaussians.h"
#include "tracker/energy.h"
#include "tracker/hand_blob.h"
#include "tracker/optimizer.h"
#include "tracker/tracker_config.h"

namespace handloop::tracker {

// One frame the fit scores: its Gaussians, the pose tracked on it and its hand blob
// (only the last frame's is used, to re-initialize on; without it no re-initialization).
struct HandFitFrame {
  std::vector<ImageGaussian> image;
  Pose pose = Pose::Zero();
  std::optional<HandBlob> blob;
};

struct HandFitResult {
  HandScales scales;
  HandModel model;
  double energy = 0.0;           // the summed score at the chosen scales
  std::vector<Pose> poses;       // each frame's pose re-optimized for the chosen model
  int candidates = 0;            // scale triples scored
  std::int64_t evaluations = 0;  // energy evaluations
};

struct HandFitScore {
  double score = 0.0;
  std::vector<Pose> poses;  // each frame's re-optimized pose
  std::int64_t evaluations = 0;
};

// One frame's score at a pose: equation 2 with E_sim's normalization E(C_I, C_I)
// replaced by sqrt(E(C_I, C_I) E(C_p, C_p)) (C_p the projected model at that pose), a
// normalized cross-correlation of the two mixtures:
//   E_sim sqrt(E(C_I, C_I) / E(C_p, C_p)) - w_c E_col - w_l E_lim - ...
// Plain equation 2 charges nothing for model mass outside the data, so it picks the
// smallest skeleton with the largest Gaussians. A Dice-like (E(C_I, C_I) + E(C_p,
// C_p)) / 2 fixes the length but still prefers Gaussians about 1.3 times too large:
// the image's unit-weight quads (sigma = side / sqrt(2)) put a mass of pi on each
// pixel of the silhouette, a projected model Gaussian 2 per pixel of its disc, and
// Dice is highest when the masses agree. The correlation does not depend on that
// factor. `energy` holds the frame's image and the model to score.
double HandFitFrameScore(Energy& energy, const CameraIntrinsics& intrinsics, const Pose& pose);

// The score of one scale triple: the sum over frames of HandFitFrameScore after
// config.pose_iterations optimizer iterations from each frame's pose (the pose moves
// with the model). energies: one per frame, its image set; their models are replaced.
HandFitScore ScoreHandScales(const HandModel& base, const HandScales& scales,
                             const CameraIntrinsics& intrinsics, std::vector<Energy>& energies,
                             const std::vector<Pose>& poses, const HandFitConfig& config,
                             const OptimizerConfig& optimizer);

// Greedy coordinate search: config.rounds passes over (length, width, sigma); each
// scale in turn tries config.steps values evenly spaced in [min_scale, max_scale]
// with the other two fixed, and keeps the best (the current value on ties). With
// config.retrack and a blob on the last frame, that frame is then initialized afresh
// from its blob with the model found (InitializeFromBlob, as on a first frame), every
// frame starts from that pose, and one more pass tries config.steps values within two
// grid spacings of each scale. The poses tracked with the default model bend the
// fingers to make it fit a hand of another size (measured: distal joints curled 80-95
// degrees on a 160 mm hand), and following the frames one by one with the new model
// drifts into the same bend. The score is ScoreHandScales. Deterministic. Throws
// std::invalid_argument for no frames or a config out of range.
HandFitResult FitHandScales(const HandModel& base, const CameraIntrinsics& intrinsics,
                            const std::vector<HandFitFrame>& frames, const HandFitConfig& config,
                            const EnergySettings& settings, double exponent_cutoff,
                            const OptimizerConfig& optimizer,
                            const InitializationConfig& initialization);

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_HAND_FITTING_H_

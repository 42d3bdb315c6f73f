// Everything the Tracker (tracker/tracker.h) can be told, from code or from key=value
// pairs (the CLI's --tracker KEY=VALUE and the scenarios' tracker overrides). Every
// key has a type and a range; unknown keys and values out of range are refused with
// a message that names the key.
#ifndef HANDLOOP_TRACKER_TRACKER_CONFIG_H_
#define HANDLOOP_TRACKER_TRACKER_CONFIG_H_

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "tracker/depth_gaussians.h"
#include "tracker/energy.h"
#include "tracker/optimizer.h"

namespace handloop::tracker {

struct ParticleConfig {
  // Particles per frame (paper section 5): P_i = Theta^{t-1} + alpha_i (Theta^{t-1} -
  // Theta^{t-2}) per DOF. Particle 0 uses alpha = alpha_mean for every DOF; the others
  // draw alpha_ij from N(alpha_mean, alpha_sigma^2), a pure function of (seed, frame,
  // particle, DOF).
  // 3: with late fusion (the default) two depth-only particles and one guided; the
  // paper found 2-3 sufficient. Depth-only runs in the suite's history used 2.
  int count = 3;
  double alpha_mean = 1.0;
  double alpha_sigma = 0.5;
  std::uint64_t seed = 1;
};

struct InitializationConfig {
  int min_blob_pixels = 150;  // the nearest blob must have this many valid pixels
  int iterations = 20;        // optimizer iterations per trial orientation
  int final_iterations = 30;  // then, on the best trial
  // Loss: no blob, or the final energy below lost_energy for lost_frames frames in a
  // row. While lost, each frame with a blob is re-initialized and accepted when its
  // energy reaches reinitialize_energy.
  double lost_energy = 0.25;
  int lost_frames = 3;
  double reinitialize_energy = 0.35;
};

struct HandFitConfig {
  // Per-user hand model (paper section 6): after fit_frames frames of tracking, a
  // greedy search over length, width and sigma scale, each over `steps` values evenly
  // in [min_scale, max_scale], maximizing a normalized equation 2 summed over those
  // frames (tracker/hand_fitting.h).
  bool enabled = false;
  // 3 frames at 15 pose iterations per candidate: smoother scores than 5 frames at 5
  // (consecutive frames add little), about 1.5 times the evaluations.
  int frames = 3;
  double min_scale = 0.8;
  double max_scale = 1.2;
  int steps = 9;
  // Passes over the three scales on the full grid (the pass around the re-initialized
  // pose follows; a second full pass changed nothing measurable and cost a third).
  int rounds = 1;
  int pose_iterations = 15;  // optimizer iterations per frame and candidate
  // Then re-initialize the last frame with the model found, from its blob, and search
  // once more around it from that pose (tracker/hand_fitting.h).
  bool retrack = true;
};

// Which energies the particles use (paper section 5).
enum class TrackerMode {
  kDepthOnly,   // every particle on the depth-only energy (equations 2-6)
  kLateFusion,  // one particle on the detection-guided energy (section 4.3), the rest
                // depth-only; the winner by the depth-only energy. Needs a forest.
};

struct DetectionConfig {
  TrackerMode mode = TrackerMode::kLateFusion;
  // The forest's model file (tracker/decision_forest.h); empty: none given here (the
  // Tracker may be handed a loaded forest instead; the handloop tools fill in the
  // default forest).
  std::string forest_path;
  double radius_of_influence_mm = 200.0;  // R_i of the label factor
  // Particles on the detection-guided energy, the last ones of the frame's set. The
  // paper keeps at least one depth-only; all of them guided is the guided energy alone
  // (an ablation: tracker/LATE_FUSION.md).
  int guided_particles = 1;
  // A guided particle then runs this many iterations on the depth-only energy (not in
  // the paper, tracker/LATE_FUSION.md): the label factor's wide depth support
  // (2 R_i) leaves its pose off the surface in depth, which the depth-only winner
  // test would always hold against it.
  // 5: measured on the suite with the default forest (tracker/LATE_FUSION.md).
  int guided_refine_iterations = 5;
  // Initialization and recovery also try every start orientation on the
  // detection-guided energy (scored, like the particles, by the depth-only energy).
  // Off by default: with the default forest it picked worse starts on the suite
  // (tracker/LATE_FUSION.md).
  bool guide_initialization = false;
  // The guided particles start from their own track, the best guided particle's last
  // two final poses, instead of the winner's, and their smoothness looks back on it:
  // a guided pose that loses a frame keeps its basin for the next one, where it may
  // win (not in the paper; measured on the suite, tracker/LATE_FUSION.md).
  // The tracks meet again when the tracker re-initializes; when a guided particle
  // wins, the winner's track takes its pose.
  bool guided_own_track = true;
  // A guided particle wins only when its final depth-only energy beats the best
  // depth-only particle's by more than this (not in the paper, where it is 0): the
  // depth-only energy hardly tells poses apart near its maximum, and a guided pose
  // that wins by less is as often worse as better.
  // 0.005 (tracked hands score 0.5-0.65): measured on the suite (tracker/LATE_FUSION.md).
  double guided_win_margin = 0.005;
  // Pixels per side of the lattice a quad's label vote samples (tracker/quad_labels.h);
  // 0: every pixel votes. 4: measured on the suite (tracker/LATE_FUSION.md).
  int votes_per_side = 4;
};

struct TrackerConfig {
  HandScales hand_scales;  // of the default model, before any fit (e.g. a known user)
  DepthGaussiansConfig depth;
  EnergyWeights weights;
  EnergyOptions energy_options;   // the paper's by default; AnatomicalEnergy() in energy.h
  double exponent_cutoff = 12.0;  // see SimilarityTerm
  OptimizerConfig optimizer;      // iterations = per particle and frame
  ParticleConfig particles;
  InitializationConfig initialization;
  HandFitConfig hand_fit;
  DetectionConfig detection;
  int threads = 1;  // particles optimized in parallel; results do not depend on it
};

// Throws std::invalid_argument naming the first key whose value is out of range (NaN
// included) or inconsistent with another (near_mm < far_mm, quad sizes).
void ValidateTrackerConfig(const TrackerConfig& config);

// Sets one key from text. Throws std::invalid_argument for an unknown key (listing
// the known ones), a value that does not parse as the key's type, or one out of range.
void SetTrackerKey(TrackerConfig* config, std::string_view key, std::string_view value);

// Applies every pair of `values` to a copy of base, then validates the result.
TrackerConfig TrackerConfigFromMap(const std::map<std::string, std::string>& values,
                                   const TrackerConfig& base = TrackerConfig());

// Parses "KEY=VALUE"; throws std::invalid_argument without '='.
std::pair<std::string, std::string> SplitKeyValue(std::string_view text);

// "depth_only" or "late_fusion".
std::string_view TrackerModeName(TrackerMode mode);

// Every key with its current value in config as text, by key name.
std::map<std::string, std::string> TrackerConfigValues(const TrackerConfig& config);

// One line per key: name, type, range, meaning (for --help).
std::string TrackerKeysHelp();

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_TRACKER_CONFIG_H_

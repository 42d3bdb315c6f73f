// The tracker's energy (paper equation 2), maximized:
//   E = E_sim - w_c E_col - w_l E_lim - w_s E_smo - w_cpl E_cpl - w_abf E_abf,
// with the paper's weights as defaults (w_c 1.0, w_l 0.2, w_s 1.0) and the two
// anatomical priors, not in the paper, off (w_cpl = w_abf = 0). EnergyOptions holds the
// terms' other parameters, all the paper's by default; PaperEnergy() and
// AnatomicalEnergy() are the two measured settings (tracker/README.md, "Convergence").
#ifndef HANDLOOP_TRACKER_ENERGY_H_
#define HANDLOOP_TRACKER_ENERGY_H_

#include <memory>
#include <vector>

#include "tracker/abduction_flexion_term.h"
#include "tracker/camera.h"
#include "tracker/collision_term.h"
#include "tracker/joint_coupling_term.h"
#include "tracker/joint_limit_term.h"
#include "tracker/similarity_term.h"
#include "tracker/smoothness_term.h"

namespace handloop::tracker {

struct EnergyWeights {
  double collision = 1.0;
  double limits = 0.2;
  double smoothness = 1.0;
  double coupling = 0.0;           // E_cpl, DIP flexion following PIP flexion
  double abduction_flexion = 0.0;  // E_abf, the MCP abduction limit in flexion
};

// The terms' parameters other than weights; the defaults are the paper's energy.
struct EnergyOptions {
  ExclusivityConfig exclusivity;               // E_sim's soft exclusivity (off: cap_scale 0)
  double surface_depth_scale = 1.0;            // k in E_sim's d_p = z - k sigma_h
  double collision_sigma_scale = 1.0;          // E_col's sigmas, times the model's
  double collision_contact = 0.0;              // E_col counts overlap beyond contact (0: all)
  double collision_thumb_contact_scale = 1.0;  // thumb-finger pairs: contact times this
  double coupling_ratio = 2.0 / 3.0;           // E_cpl's DIP / PIP ratio
  double abduction_reduction = 0.8;            // E_abf's share c of the limit full flexion takes
};

struct EnergySettings {
  EnergyWeights weights;
  EnergyOptions options;
};

// The paper's energy: the defaults.
EnergySettings PaperEnergy();
// The best measured on the simulator's named poses (tests/tracker/convergence_test.cc:
// 12 of 12 converge against 4, the sweep 265 / 288 runs): w_c 5, w_cpl 0.3, w_abf 0.3,
// exclusivity cap 0.5 (sharpness 4), collisions beyond contact 1.0 (thumb-finger pairs
// too: the 0.7 there made up for the simulator's fist sinking the thumb into the middle
// finger), the other options the paper's.
EnergySettings AnatomicalEnergy();

struct EnergyParts {
  double similarity = 0.0;
  double collision = 0.0;
  double limits = 0.0;
  double smoothness = 0.0;
  double coupling = 0.0;
  double abduction_flexion = 0.0;
  double total = 0.0;
};

class Energy {
 public:
  // Keeps a copy of the model. factor: the similarity factor of E_sim (depth-only:
  // DepthSimilarityFactor). Throws std::invalid_argument for options out of range.
  Energy(const HandModel& model, const CameraIntrinsics& intrinsics,
         std::shared_ptr<const SimilarityFactor> factor, const EnergyWeights& weights = {},
         double exponent_cutoff = 12.0, const EnergyOptions& options = {});

  void SetImage(std::vector<ImageGaussian> image) { similarity_.SetImage(std::move(image)); }
  // A frame's image shared with other energies of the same cutoff and exclusivity
  // (made by MakeImage of any of them): the index is built once, not per energy.
  void SetImage(std::shared_ptr<const SimilarityImage> image) {
    similarity_.SetImage(std::move(image));
  }
  std::shared_ptr<const SimilarityImage> MakeImage(std::vector<ImageGaussian> image) const {
    return similarity_.MakeImage(std::move(image));
  }
  // Replaces the model (E_col's pairs and normalization with it); keeps the image and
  // the smoothness history, so a per-user fit scores many models on one frame without
  // rebuilding the image's index each time.
  void SetModel(const HandModel& model);
  SmoothnessTerm& smoothness() { return smoothness_; }
  const HandModel& model() const { return model_; }
  const SimilarityTerm& similarity() const { return similarity_; }

  // E at pose; when gradient is not null it is set to dE / d pose (analytic). Counts
  // the work in counters(). parts, when not null, gets each term's value.
  double Evaluate(const Pose& pose, PoseGradient* gradient, EnergyParts* parts = nullptr);

  const EnergyCounters& counters() const { return counters_; }
  void ResetCounters() { counters_ = EnergyCounters(); }

 private:
  HandModel model_;
  EnergyWeights weights_;
  EnergyOptions options_;
  SimilarityTerm similarity_;
  CollisionTerm collision_;
  JointLimitTerm limits_;
  SmoothnessTerm smoothness_;
  JointCouplingTerm coupling_;
  AbductionFlexionTerm abduction_flexion_;
  EnergyCounters counters_;
};

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_ENERGY_H_

// The tracker's energy (paper equation 2), maximized:
//   E = E_sim - w_c E_col - w_l E_lim - w_s E_smo,
// with the paper's weights as defaults (w_c 1.0, w_l 0.2, w_s 1.0).
#ifndef HANDLOOP_TRACKER_ENERGY_H_
#define HANDLOOP_TRACKER_ENERGY_H_

#include <memory>
#include <vector>

#include "tracker/camera.h"
#include "tracker/collision_term.h"
#include "tracker/joint_limit_term.h"
#include "tracker/similarity_term.h"
#include "tracker/smoothness_term.h"

namespace handloop::tracker {

struct EnergyWeights {
  double collision = 1.0;
  double limits = 0.2;
  double smoothness = 1.0;
};

struct EnergyParts {
  double similarity = 0.0;
  double collision = 0.0;
  double limits = 0.0;
  double smoothness = 0.0;
  double total = 0.0;
};

class Energy {
 public:
  // Keeps a copy of the model. factor: the similarity factor of E_sim (depth-only:
  // DepthSimilarityFactor).
  Energy(const HandModel& model, const CameraIntrinsics& intrinsics,
         std::shared_ptr<const SimilarityFactor> factor, const EnergyWeights& weights = {},
         double exponent_cutoff = 12.0);

  void SetImage(std::vector<ImageGaussian> image) { similarity_.SetImage(std::move(image)); }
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
  SimilarityTerm similarity_;
  CollisionTerm collision_;
  JointLimitTerm limits_;
  SmoothnessTerm smoothness_;
  EnergyCounters counters_;
};

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_ENERGY_H_

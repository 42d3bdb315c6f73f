#include "tracker/hand_fitting.h"

#include <memory>
#include <stdexcept>

namespace handloop::tracker {
namespace {

struct Score {
  double energy = 0.0;
  std::vector<Pose> poses;
};

}  // namespace

HandFitResult FitHandScales(const HandModel& base, const CameraIntrinsics& intrinsics,
                            const std::vector<HandFitFrame>& frames, const HandFitConfig& config,
                            const EnergyWeights& weights, double exponent_cutoff,
                            const OptimizerConfig& optimizer) {
  if (frames.empty()) throw std::invalid_argument("FitHandScales: no frames");
  if (!(config.min_scale > 0.0 && config.min_scale < config.max_scale) || config.steps < 2 ||
      config.rounds < 1 || config.pose_iterations < 0) {
    throw std::invalid_argument("FitHandScales: config out of range");
  }
  const auto factor = std::make_shared<DepthSimilarityFactor>();
  OptimizerConfig pose_optimizer = optimizer;
  pose_optimizer.iterations = config.pose_iterations;
  HandFitResult result;
  const auto score = [&](const HandScales& scales) {
    const HandModel model = ScaledHandModel(base, scales.length, scales.width, scales.sigma);
    Energy energy(model, intrinsics, factor, weights, exponent_cutoff);
    Score s;
    for (const HandFitFrame& frame : frames) {
      energy.SetImage(frame.image);
      const OptimizerResult optimized = MaximizeEnergy(energy, frame.pose, pose_optimizer);
      s.energy += optimized.energy;
      s.poses.push_back(optimized.pose);
    }
    ++result.candidates;
    result.evaluations += energy.counters().evaluations;
    return s;
  };

  HandScales best;
  Score best_score = score(best);
  for (int round = 0; round < config.rounds; ++round) {
    for (double HandScales::*scale :
         {&HandScales::length, &HandScales::width, &HandScales::sigma}) {
      for (int step = 0; step < config.steps; ++step) {
        HandScales candidate = best;
        candidate.*scale =
            config.min_scale + (config.max_scale - config.min_scale) * step / (config.steps - 1);
        if (candidate.*scale == best.*scale) continue;
        Score candidate_score = score(candidate);
        if (candidate_score.energy > best_score.energy) {
          best = candidate;
          best_score = std::move(candidate_score);
        }
      }
    }
  }
  result.scales = best;
  result.model = ScaledHandModel(base, best.length, best.width, best.sigma);
  result.energy = best_score.energy;
  result.poses = std::move(best_score.poses);
  return result;
}

}  // namespace handloop::tracker

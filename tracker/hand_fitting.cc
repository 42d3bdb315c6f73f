#include "tracker/hand_fitting.h"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "tracker/gaussian_overlap.h"

namespace handloop::tracker {
namespace {

// E(C_p, C_p): the projected model's 2D self-similarity (equation 3, every ordered
// pair, each Gaussian with itself), projected as E_sim projects.
double ProjectedSelfSimilarity(const HandModel& model, const CameraIntrinsics& intrinsics,
                               const Pose& pose) {
  const std::vector<PosedGaussian> posed =
      PoseGaussians(model, ForwardKinematics(model.skeleton, pose));
  const double focal = std::sqrt(intrinsics.fx * intrinsics.fy);
  std::vector<Eigen::Vector3d> projected;  // u, v, sigma^2
  for (const PosedGaussian& g : posed) {
    const double z = g.center.z();
    if (!(z > g.sigma)) continue;
    const double sigma = g.sigma * focal / z;
    projected.emplace_back(intrinsics.fx * g.center.x() / z, intrinsics.fy * g.center.y() / z,
                           sigma * sigma);
  }
  double sum = 0.0;
  for (const Eigen::Vector3d& a : projected) {
    for (const Eigen::Vector3d& b : projected) {
      sum += Overlap2d(a.z(), b.z(), (a.head<2>() - b.head<2>()).squaredNorm());
    }
  }
  return sum;
}

}  // namespace

HandFitScore ScoreHandScales(const HandModel& base, const HandScales& scales,
                             const CameraIntrinsics& intrinsics,
                             const std::vector<HandFitFrame>& frames, const HandFitConfig& config,
                             const EnergySettings& settings, double exponent_cutoff,
                             const OptimizerConfig& optimizer) {
  const HandModel model = ScaledHandModel(base, scales.length, scales.width, scales.sigma);
  Energy energy(model, intrinsics, std::make_shared<DepthSimilarityFactor>(), settings.weights,
                exponent_cutoff, settings.options);
  OptimizerConfig pose_optimizer = optimizer;
  pose_optimizer.iterations = config.pose_iterations;
  HandFitScore score;
  for (const HandFitFrame& frame : frames) {
    energy.SetImage(frame.image);
    const OptimizerResult optimized = MaximizeEnergy(energy, frame.pose, pose_optimizer);
    EnergyParts parts;
    energy.Evaluate(optimized.pose, nullptr, &parts);
    const double image_self = energy.similarity().normalization();
    const double cross = parts.similarity * image_self;
    const double model_self = ProjectedSelfSimilarity(model, intrinsics, optimized.pose);
    score.score += 2.0 * cross / (image_self + model_self) - (parts.similarity - parts.total);
    score.poses.push_back(optimized.pose);
  }
  score.evaluations = energy.counters().evaluations;
  return score;
}

HandFitResult FitHandScales(const HandModel& base, const CameraIntrinsics& intrinsics,
                            const std::vector<HandFitFrame>& frames, const HandFitConfig& config,
                            const EnergySettings& settings, double exponent_cutoff,
                            const OptimizerConfig& optimizer) {
  if (frames.empty()) throw std::invalid_argument("FitHandScales: no frames");
  if (!(config.min_scale > 0.0 && config.min_scale < config.max_scale) || config.steps < 2 ||
      config.rounds < 1 || config.pose_iterations < 0) {
    throw std::invalid_argument("FitHandScales: config out of range");
  }
  HandFitResult result;
  const auto score = [&](const HandScales& scales) {
    HandFitScore s = ScoreHandScales(base, scales, intrinsics, frames, config, settings,
                                     exponent_cutoff, optimizer);
    ++result.candidates;
    result.evaluations += s.evaluations;
    return s;
  };

  HandScales best;
  HandFitScore best_score = score(best);
  for (int round = 0; round < config.rounds; ++round) {
    for (double HandScales::*scale :
         {&HandScales::length, &HandScales::width, &HandScales::sigma}) {
      for (int step = 0; step < config.steps; ++step) {
        HandScales candidate = best;
        candidate.*scale =
            config.min_scale + (config.max_scale - config.min_scale) * step / (config.steps - 1);
        if (candidate.*scale == best.*scale) continue;
        HandFitScore candidate_score = score(candidate);
        if (candidate_score.score > best_score.score) {
          best = candidate;
          best_score = std::move(candidate_score);
        }
      }
    }
  }
  result.scales = best;
  result.model = ScaledHandModel(base, best.length, best.width, best.sigma);
  result.energy = best_score.score;
  result.poses = std::move(best_score.poses);
  return result;
}

}  // namespace handloop::tracker

#include "tracker/hand_fitting.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>

#include "tracker/gaussian_overlap.h"
#include "tracker/initialization.h"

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

// One greedy pass over the three scales; scale s tries values(s) in order.
template <typename Values>
void GreedyPass(const Values& values, HandScales* best, HandFitScore* best_score,
                const std::function<HandFitScore(const HandScales&)>& score) {
  for (double HandScales::*scale : {&HandScales::length, &HandScales::width, &HandScales::sigma}) {
    for (const double value : values(best->*scale)) {
      HandScales candidate = *best;
      candidate.*scale = value;
      if (candidate.*scale == best->*scale) continue;
      HandFitScore candidate_score = score(candidate);
      if (candidate_score.score > best_score->score) {
        *best = candidate;
        *best_score = std::move(candidate_score);
      }
    }
  }
}

}  // namespace

double HandFitFrameScore(Energy& energy, const CameraIntrinsics& intrinsics, const Pose& pose) {
  EnergyParts parts;
  energy.Evaluate(pose, nullptr, &parts);
  const double image_self = energy.similarity().normalization();
  const double model_self = ProjectedSelfSimilarity(energy.model(), intrinsics, pose);
  if (!(image_self > 0.0 && model_self > 0.0)) return parts.total - parts.similarity;
  return parts.similarity * std::sqrt(image_self / model_self) - (parts.similarity - parts.total);
}

HandFitScore ScoreHandScales(const HandModel& base, const HandScales& scales,
                             const CameraIntrinsics& intrinsics, std::vector<Energy>& energies,
                             const std::vector<Pose>& poses, const HandFitConfig& config,
                             const OptimizerConfig& optimizer) {
  const HandModel model = ScaledHandModel(base, scales.length, scales.width, scales.sigma);
  OptimizerConfig pose_optimizer = optimizer;
  pose_optimizer.iterations = config.pose_iterations;
  HandFitScore score;
  for (size_t i = 0; i < energies.size(); ++i) {
    Energy& energy = energies[i];
    energy.SetModel(model);
    const std::int64_t before = energy.counters().evaluations;
    const OptimizerResult optimized = MaximizeEnergy(energy, poses[i], pose_optimizer);
    score.score += HandFitFrameScore(energy, intrinsics, optimized.pose);
    score.poses.push_back(optimized.pose);
    score.evaluations += energy.counters().evaluations - before;
  }
  return score;
}

HandFitResult FitHandScales(const HandModel& base, const CameraIntrinsics& intrinsics,
                            const std::vector<HandFitFrame>& frames, const HandFitConfig& config,
                            const EnergySettings& settings, double exponent_cutoff,
                            const OptimizerConfig& optimizer,
                            const InitializationConfig& initialization) {
  if (frames.empty()) throw std::invalid_argument("FitHandScales: no frames");
  if (!(config.min_scale > 0.0 && config.min_scale < config.max_scale) || config.steps < 2 ||
      config.rounds < 1 || config.pose_iterations < 0) {
    throw std::invalid_argument("FitHandScales: config out of range");
  }
  // One energy per frame, so each frame's image index is built once.
  std::vector<Energy> energies;
  for (const HandFitFrame& frame : frames) {
    energies.emplace_back(base, intrinsics, std::make_shared<DepthSimilarityFactor>(),
                          settings.weights, exponent_cutoff, settings.options);
    energies.back().SetImage(frame.image);
  }
  std::vector<Pose> poses;
  for (const HandFitFrame& frame : frames) poses.push_back(frame.pose);

  HandFitResult result;
  const std::function<HandFitScore(const HandScales&)> score = [&](const HandScales& scales) {
    HandFitScore s = ScoreHandScales(base, scales, intrinsics, energies, poses, config, optimizer);
    ++result.candidates;
    result.evaluations += s.evaluations;
    return s;
  };
  const double spacing = (config.max_scale - config.min_scale) / (config.steps - 1);
  const auto grid = [&](double /*current*/) {
    std::vector<double> values;
    for (int step = 0; step < config.steps; ++step) {
      values.push_back(config.min_scale + spacing * step);
    }
    return values;
  };

  HandScales best;
  HandFitScore best_score = score(best);
  for (int round = 0; round < config.rounds; ++round) GreedyPass(grid, &best, &best_score, score);

  if (config.retrack && frames.back().blob) {
    // The last frame initialized afresh with the model found, as on a first frame; its
    // pose starts every frame (they are consecutive), since following the frames one
    // by one drifts into the same bent fingers.
    const HandModel model = ScaledHandModel(base, best.length, best.width, best.sigma);
    Energy& energy = energies.back();
    energy.SetModel(model);
    const std::int64_t before = energy.counters().evaluations;
    const Pose start =
        InitializeFromBlob(energy, *frames.back().blob, initialization, optimizer).pose;
    result.evaluations += energy.counters().evaluations - before;
    for (Pose& pose : poses) pose = start;
    // Finer values around the ones found, from the new poses.
    const auto near = [&](double current) {
      std::vector<double> values;
      for (int step = 0; step < config.steps; ++step) {
        const double value = current - 2.0 * spacing + 4.0 * spacing * step / (config.steps - 1);
        if (value >= config.min_scale && value <= config.max_scale) values.push_back(value);
      }
      return values;
    };
    best_score = score(best);
    GreedyPass(near, &best, &best_score, score);
  }
  result.scales = best;
  result.model = ScaledHandModel(base, best.length, best.width, best.sigma);
  result.energy = best_score.score;
  result.poses = std::move(best_score.poses);
  return result;
}

}  // namespace handloop::tracker

#include "tracker/tracker.h"

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "tracker/depth_gaussians.h"
#include "tracker/energy.h"
#include "tracker/hand_blob.h"
#include "tracker/initialization.h"
#include "tracker/optimizer.h"
#include "tracker/particles.h"
#include "tracker/quad_labels.h"

namespace handloop::tracker {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void CheckIntrinsics(const CameraIntrinsics& k) {
  if (!(k.fx > 0.0 && std::isfinite(k.fx)) || !(k.fy > 0.0 && std::isfinite(k.fy)) ||
      !std::isfinite(k.cx) || !std::isfinite(k.cy) || k.width <= 0 || k.height <= 0) {
    throw std::invalid_argument(
        "Tracker: intrinsics need finite focal lengths > 0, a finite principal point and a "
        "positive image size (got fx " +
        std::to_string(k.fx) + ", fy " + std::to_string(k.fy) + ", " + std::to_string(k.width) +
        " x " + std::to_string(k.height) + ")");
  }
}

std::shared_ptr<const DecisionForest> ForestFor(const TrackerConfig& config,
                                                std::shared_ptr<const DecisionForest> forest) {
  if (config.detection.mode != TrackerMode::kLateFusion) return nullptr;
  if (forest) return forest;
  if (config.detection.forest_path.empty()) {
    throw std::invalid_argument(
        "Tracker: late_fusion needs a decision forest: pass one, set the key forest=PATH, or "
        "choose mode=depth_only");
  }
  return LoadDecisionForest(config.detection.forest_path);
}

}  // namespace

std::shared_ptr<const DecisionForest> LoadDecisionForest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("decision forest " + path + ": cannot be read");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  try {
    return std::make_shared<const DecisionForest>(DecisionForest::Deserialize(bytes.str()));
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument("decision forest " + path + ": " + error.what());
  }
}

std::string_view TrackingStatusName(TrackingStatus status) {
  switch (status) {
    case TrackingStatus::kTracking:
      return "tracking";
    case TrackingStatus::kLost:
      return "lost";
    case TrackingStatus::kReinitialized:
      return "reinitialized";
  }
  return "unknown";
}

struct Tracker::State {
  CameraIntrinsics intrinsics;
  TrackerConfig config;
  std::shared_ptr<const DecisionForest> forest;  // late fusion only
  HandModel model;
  HandScales scales;
  DepthGaussiansBuilder builder;
  DepthGaussians gaussians;
  // One energy per worker thread, depth-only and (late fusion) detection-guided;
  // every particle's result is independent of which worker ran it (every worker's
  // energies hold the same model, image and histories).
  std::vector<Energy> energies;
  std::vector<Energy> guided_energies;
  std::int64_t frames = 0;
  bool has_pose = false;
  bool lost = true;  // initialize on the next frame with a blob
  int bad_frames = 0;
  Pose previous = Pose::Zero(), before_previous = Pose::Zero();
  // Where the guided particles start and what their smoothness looks back on: the
  // winner's last poses, or with guided_own_track the best usable guided particle's
  // (the winner's on a frame without one).
  Pose guided_previous = Pose::Zero(), guided_before_previous = Pose::Zero();
  bool fitted = false;
  std::vector<HandFitFrame> fit_frames;

  State(const CameraIntrinsics& k, const TrackerConfig& c, std::shared_ptr<const DecisionForest> f)
      : intrinsics(k),
        config(c),
        forest(std::move(f)),
        model(ScaledHandModel(DefaultHandModel(), c.hand_scales.length, c.hand_scales.width,
                              c.hand_scales.sigma)),
        scales(c.hand_scales),
        builder(c.depth) {
    MakeEnergies();
  }

  void MakeEnergies() {
    energies.clear();
    const int workers = std::max(1, std::min(config.threads, config.particles.count));
    const auto factor = std::make_shared<DepthSimilarityFactor>();
    for (int i = 0; i < workers; ++i) {
      energies.emplace_back(model, intrinsics, factor, config.weights, config.exponent_cutoff,
                            config.energy_options);
    }
    guided_energies.clear();
    if (!forest) return;
    const auto labels =
        std::make_shared<LabelSimilarityFactor>(config.detection.radius_of_influence_mm);
    for (int i = 0; i < workers; ++i) {
      guided_energies.emplace_back(model, intrinsics, labels, config.weights,
                                   config.exponent_cutoff, config.energy_options);
    }
  }

  Energy* Guided(size_t worker) {
    return guided_energies.empty() ? nullptr : &guided_energies[worker];
  }

  // Every energy has the config's cutoff and exclusivity: they share one image.
  void SetImage() {
    const std::shared_ptr<const SimilarityImage> image = energies[0].MakeImage(gaussians.gaussians);
    for (std::vector<Energy>* set : {&energies, &guided_energies}) {
      for (Energy& energy : *set) {
        energy.SetImage(image);
        energy.ResetCounters();
      }
    }
  }

  void LabelQuadsWithForest(const cv::Mat& depth, TrackResult* result) {
    if (!forest) return;
    const Clock::time_point start = Clock::now();
    const QuadLabelStats stats = LabelQuads(*forest, depth, gaussians.filtered,
                                            &gaussians.gaussians, config.detection.votes_per_side);
    result->counters.labelled_pixels = stats.pixels_classified;
    result->counters.hand_quads = stats.hand_quads;
    result->timings.labelling_ms = MillisecondsSince(start);
  }

  // What every frame's result reports, whatever happened: the pose's keypoints, the
  // model's scales; the frame counted.
  void Finish(TrackResult* result) {
    result->has_pose = has_pose;
    result->keypoints = ForwardKinematics(model.skeleton, result->pose).Keypoints();
    result->hand_scales = scales;
    ++frames;
  }

  void AddCounters(TrackerCounters* counters) const {
    for (const std::vector<Energy>* set : {&energies, &guided_energies}) {
      for (const Energy& energy : *set) {
        counters->gaussian_pairs += energy.counters().gaussian_pairs;
        counters->evaluations += energy.counters().evaluations;
      }
    }
  }

  // Optimizes every particle on its energy; returns the results in particle order,
  // each with its depth-only energy (a guided particle's is evaluated at its end).
  std::vector<OptimizerResult> OptimizeParticles(const std::vector<Particle>& particles) {
    std::vector<OptimizerResult> results(particles.size());
    for (Energy& energy : energies) energy.smoothness().SetHistory(previous, before_previous);
    for (Energy& energy : guided_energies) {
      energy.smoothness().SetHistory(guided_previous, guided_before_previous);
    }
    const auto run = [&](size_t worker) {
      for (size_t i = worker; i < particles.size(); i += energies.size()) {
        Energy& depth_only = energies[worker];
        if (particles[i].energy == ParticleEnergy::kDepthOnly) {
          results[i] = MaximizeEnergy(depth_only, particles[i].start, config.optimizer);
          continue;
        }
        // A guided particle is refined and scored on the depth-only energy with its own
        // track's smoothness (the winner's, unless guided_own_track).
        depth_only.smoothness().SetHistory(guided_previous, guided_before_previous);
        const OptimizerResult guided =
            MaximizeEnergy(*Guided(worker), particles[i].start, config.optimizer);
        if (config.detection.guided_refine_iterations > 0) {
          OptimizerConfig refine = config.optimizer;
          refine.iterations = config.detection.guided_refine_iterations;
          results[i] = MaximizeEnergy(depth_only, guided.pose, refine);
          results[i].iterations += guided.iterations;
        } else {
          results[i] = guided;
          results[i].energy = depth_only.Evaluate(guided.pose, nullptr);
        }
        // Guided particles come last, so no depth-only one follows on this worker;
        // restored all the same, so the order is not a hidden contract.
        depth_only.smoothness().SetHistory(previous, before_previous);
      }
    };
    if (energies.size() == 1) {
      run(0);
    } else {
      std::vector<std::thread> threads;
      for (size_t worker = 1; worker < energies.size(); ++worker) threads.emplace_back(run, worker);
      run(0);
      for (std::thread& thread : threads) thread.join();
    }
    return results;
  }

  void Initialize(TrackResult* result) {
    const Clock::time_point start = Clock::now();
    const std::optional<HandBlob> blob =
        FindNearestBlob(gaussians.filtered, intrinsics, config.initialization.min_blob_pixels);
    if (blob) {
      Energy* guided = config.detection.guide_initialization ? Guided(0) : nullptr;
      const InitializationResult init =
          InitializeFromBlob(energies[0], guided, *blob, config.initialization, config.optimizer);
      result->guided_winner = init.guided;
      result->counters.initialization_trials = init.trials;
      result->counters.iterations += init.iterations;
      if (std::isfinite(init.energy) && init.pose.allFinite() &&
          init.energy >= config.initialization.reinitialize_energy) {
        result->status = TrackingStatus::kReinitialized;
        result->pose = init.pose;
        result->energy = init.energy;
        previous = before_previous = init.pose;
        guided_previous = guided_before_previous = init.pose;
        has_pose = true;
        lost = false;
        bad_frames = 0;
      }
    }
    result->timings.initialization_ms = MillisecondsSince(start);
  }

  void TrackParticles(TrackResult* result) {
    const Clock::time_point start = Clock::now();
    std::vector<Particle> particles =
        ExtrapolatedParticles(previous, before_previous, config.particles, frames);
    const int particle_count = static_cast<int>(particles.size());
    const int first_guided =
        forest ? particle_count - std::min(config.detection.guided_particles, particle_count)
               : particle_count;
    if (first_guided < particle_count) {
      // The guided particles start from the guided track (the winner's unless
      // guided_own_track), each with the factors of its own index.
      const std::vector<Particle> own =
          ExtrapolatedParticles(guided_previous, guided_before_previous, config.particles, frames);
      for (int i = first_guided; i < particle_count; ++i) {
        particles[i].start = own[i].start;
        particles[i].energy = ParticleEnergy::kDetectionGuided;
      }
    }
    const std::vector<OptimizerResult> optimized = OptimizeParticles(particles);
    std::vector<double> energies(optimized.size());
    for (size_t i = 0; i < optimized.size(); ++i) {
      result->counters.iterations += optimized[i].iterations;
      const bool usable = std::isfinite(optimized[i].energy) && optimized[i].pose.allFinite();
      energies[i] = usable ? optimized[i].energy : std::numeric_limits<double>::quiet_NaN();
    }
    const ParticleChoice choice =
        ChooseParticle(particles, energies, config.detection.guided_win_margin);
    const int winner = choice.winner;
    result->counters.particles = static_cast<std::int64_t>(particles.size());
    result->timings.optimization_ms = MillisecondsSince(start);
    if (winner < 0 || optimized[winner].energy < config.initialization.lost_energy) {
      ++bad_frames;
    } else {
      bad_frames = 0;
    }
    if (winner >= 0) {
      result->pose = optimized[winner].pose;
      result->energy = optimized[winner].energy;
      result->winning_particle = winner;
      result->guided_winner = particles[winner].energy == ParticleEnergy::kDetectionGuided;
      before_previous = previous;
      previous = result->pose;
    } else {
      result->pose = previous;
    }
    if (choice.best_guided >= 0) result->guided_pose = optimized[choice.best_guided].pose;
    // After a guided win the winner's track has the guided pose, but its velocity
    // still comes from the previous winner: carrying the guided track's instead was
    // measured and not taken (tracker/LATE_FUSION.md).
    if (config.detection.guided_own_track && choice.best_guided >= 0) {
      guided_before_previous = guided_previous;
      guided_previous = optimized[choice.best_guided].pose;
    } else {
      guided_previous = previous;
      guided_before_previous = before_previous;
    }
    if (bad_frames >= config.initialization.lost_frames) {
      lost = true;
      result->status = TrackingStatus::kLost;
      result->winning_particle = -1;
      result->guided_winner = false;
    } else {
      result->status = TrackingStatus::kTracking;
    }
  }

  // Collects the first good frames; once there are enough, refits the model.
  void FitHand(TrackResult* result) {
    if (!config.hand_fit.enabled || fitted || result->status == TrackingStatus::kLost) return;
    fit_frames.push_back({gaussians.gaussians, result->pose, std::nullopt});
    if (static_cast<int>(fit_frames.size()) < config.hand_fit.frames) return;
    const Clock::time_point start = Clock::now();
    // The fit re-initializes on the last frame (this one).
    fit_frames.back().blob =
        FindNearestBlob(gaussians.filtered, intrinsics, config.initialization.min_blob_pixels);
    const HandFitResult fit =
        FitHandScales(DefaultHandModel(), intrinsics, fit_frames, config.hand_fit,
                      {config.weights, config.energy_options}, config.exponent_cutoff,
                      config.optimizer, config.initialization);
    model = fit.model;
    scales = fit.scales;
    MakeEnergies();
    SetImage();
    // The fit's last pose (on this frame) for the fitted model, a few more iterations.
    Energy& energy = energies[0];
    energy.smoothness().ClearHistory();
    OptimizerResult best = MaximizeEnergy(energy, fit.poses.back(), config.optimizer);
    result->counters.iterations += best.iterations;
    previous = before_previous = best.pose;
    guided_previous = guided_before_previous = best.pose;
    result->pose = previous;
    result->guided_pose.reset();  // the particles' poses are of the model before the fit
    result->energy = best.energy;
    result->counters.evaluations += fit.evaluations;
    fitted = true;
    fit_frames.clear();
    result->timings.hand_fit_ms = MillisecondsSince(start);
  }
};

Tracker::Tracker(const CameraIntrinsics& intrinsics, const TrackerConfig& config,
                 std::shared_ptr<const DecisionForest> forest) {
  CheckIntrinsics(intrinsics);
  ValidateTrackerConfig(config);
  state_ = std::make_unique<State>(intrinsics, config, ForestFor(config, std::move(forest)));
}

Tracker::~Tracker() = default;
Tracker::Tracker(Tracker&&) noexcept = default;
Tracker& Tracker::operator=(Tracker&&) noexcept = default;

TrackResult Tracker::Track(const cv::Mat& depth, double timestamp_s) {
  State& s = *state_;
  if (depth.empty()) throw std::invalid_argument("Tracker::Track: the depth frame is empty");
  if (depth.type() != CV_16UC1) {
    throw std::invalid_argument("Tracker::Track: the depth frame must be CV_16UC1 (16-bit mm)");
  }
  if (!std::isfinite(timestamp_s)) {
    throw std::invalid_argument("Tracker::Track: the timestamp is not finite");
  }
  // A frame of another size is a sensor fault (a mode switch, a corrupt transfer), not
  // a caller's bug: nothing in it can be trusted, so it is lost with the last pose
  // held, and the next frame of the right size re-initializes from its depth.
  if (depth.cols != s.intrinsics.width || depth.rows != s.intrinsics.height) {
    s.lost = true;
    s.bad_frames = 0;
    TrackResult result;
    result.pose = s.previous;
    s.Finish(&result);
    return result;
  }
  const Clock::time_point start = Clock::now();
  TrackResult result;
  result.pose = s.previous;

  const Clock::time_point preprocess = Clock::now();
  s.builder.Compute(depth, &s.gaussians);
  result.timings.preprocess_ms = MillisecondsSince(preprocess);
  s.LabelQuadsWithForest(depth, &result);
  const Clock::time_point image = Clock::now();
  s.SetImage();
  result.counters.quads = s.gaussians.stats.leaves;
  result.timings.preprocess_ms += MillisecondsSince(image);

  if (s.gaussians.stats.pixels_used < s.config.initialization.min_blob_pixels) {
    s.lost = true;  // no data: nothing to track
  } else if (s.lost) {
    s.Initialize(&result);
  } else {
    s.TrackParticles(&result);
  }
  s.FitHand(&result);
  s.AddCounters(&result.counters);

  if (!result.pose.allFinite()) result.pose = Pose::Zero();  // never reached on finite input
  s.Finish(&result);
  result.timings.total_ms = MillisecondsSince(start);
  return result;
}

void Tracker::Reset() {
  state_->lost = true;
  state_->bad_frames = 0;
}

const HandModel& Tracker::model() const { return state_->model; }
const TrackerConfig& Tracker::config() const { return state_->config; }
std::int64_t Tracker::frames() const { return state_->frames; }

}  // namespace handloop::tracker

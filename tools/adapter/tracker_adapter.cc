#include "tools/adapter/tracker_adapter.h"

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>

#include "sim/input_error.h"

namespace handloop::adapter {
namespace {

const std::vector<std::string>& Stages() {
  static const std::vector<std::string> names = {"preprocess", "labelling", "initialization",
                                                 "optimization", "hand_fit"};
  return names;
}

const std::vector<std::string>& Counters() {
  static const std::vector<std::string> names = {
      "quads",      "hand_quads", "labelled_pixels",       "gaussian_pairs", "evaluations",
      "iterations", "particles",  "initialization_trials", "guided_winner"};
  return names;
}

// Loads each forest file once; the trackers share it.
class ForestCache {
 public:
  std::shared_ptr<const tracker::DecisionForest> Get(const std::string& path) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& forest = forests_[path];
    if (!forest) forest = tracker::LoadDecisionForest(path);
    return forest;
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const tracker::DecisionForest>> forests_;
};

// The keys that differ from the defaults, for the report.
std::string ConfigDescription(const tracker::TrackerConfig& config) {
  const std::map<std::string, std::string> defaults =
      tracker::TrackerConfigValues(tracker::TrackerConfig());
  std::string text = "handloop::tracker::Tracker";
  for (const auto& [key, value] : tracker::TrackerConfigValues(config)) {
    const auto found = defaults.find(key);
    if (found == defaults.end() || found->second != value) text += " " + key + "=" + value;
  }
  return text;
}

}  // namespace

tracker::CameraIntrinsics TrackerIntrinsics(const sim::CameraIntrinsics& intrinsics) {
  tracker::CameraIntrinsics result;
  result.width = intrinsics.width;
  result.height = intrinsics.height;
  result.fx = intrinsics.fx;
  result.fy = intrinsics.fy;
  result.cx = intrinsics.cx;
  result.cy = intrinsics.cy;
  return result;
}

tracker::TrackerConfig TrackerConfigForRequest(const sim::TrackerRequest& request) {
  tracker::TrackerConfig config;
  config.threads = request.threads;
  for (const auto& [key, value] : request.overrides) {
    try {
      tracker::SetTrackerKey(&config, key, value);
    } catch (const std::invalid_argument& error) {
      const auto line = request.override_lines.find(key);
      const std::string where =
          line != request.override_lines.end() ? line->second.Text() : request.scenario_file;
      throw sim::InputError(where + ": tracker." + key + ": " + error.what());
    }
  }
  for (const std::string& assignment : request.command_line_overrides) {
    try {
      const auto [key, value] = tracker::SplitKeyValue(assignment);
      tracker::SetTrackerKey(&config, key, value);
    } catch (const std::invalid_argument& error) {
      throw sim::InputError("--tracker " + assignment + ": " + error.what());
    }
  }
  try {
    tracker::ValidateTrackerConfig(config);
  } catch (const std::invalid_argument& error) {
    throw sim::InputError(request.scenario_file + ": tracker: " + error.what());
  }
  return config;
}

std::string DefaultForestPath() {
  if (const char* path = std::getenv("HANDLOOP_FOREST"); path != nullptr && *path != '\0') {
    return path;
  }
  const std::string built = HANDLOOP_BUILT_FOREST;
  for (const std::string& candidate : {built, std::string(HANDLOOP_INSTALLED_FOREST)}) {
    std::error_code error;
    if (std::filesystem::is_regular_file(candidate, error)) return candidate;
  }
  return built;
}

TrackerAdapter::TrackerAdapter(const sim::CameraIntrinsics& intrinsics,
                               const tracker::TrackerConfig& config,
                               std::shared_ptr<const tracker::DecisionForest> forest)
    : tracker_(TrackerIntrinsics(intrinsics), config, std::move(forest)),
      description_(ConfigDescription(config)) {}

sim::TrackerOutput TrackerAdapter::Track(const cv::Mat& depth, double timestamp_s) {
  const tracker::TrackResult result = tracker_.Track(depth, timestamp_s);
  sim::TrackerOutput output;
  for (int k = 0; k < sim::kNumKeypoints; ++k) output.keypoints[k] = result.keypoints[k];
  output.status = std::string(tracker::TrackingStatusName(result.status));
  output.has_pose = result.has_pose;
  if (result.has_pose) {
    for (int dof = 0; dof < tracker::kNumDofs; ++dof) {
      output.pose.emplace_back(std::string(tracker::GetDofInfo(dof).name), result.pose[dof]);
    }
  }
  output.total_ms = result.timings.total_ms;
  output.stage_ms = {{"preprocess", result.timings.preprocess_ms},
                     {"initialization", result.timings.initialization_ms},
                     {"optimization", result.timings.optimization_ms},
                     {"hand_fit", result.timings.hand_fit_ms},
                     {"labelling", result.timings.labelling_ms}};
  const tracker::TrackerCounters& counters = result.counters;
  output.counters = {{"quads", counters.quads},
                     {"gaussian_pairs", counters.gaussian_pairs},
                     {"evaluations", counters.evaluations},
                     {"iterations", counters.iterations},
                     {"particles", counters.particles},
                     {"initialization_trials", counters.initialization_trials},
                     {"hand_quads", counters.hand_quads},
                     {"labelled_pixels", counters.labelled_pixels},
                     {"guided_winner", result.guided_winner ? 1 : 0}};
  return output;
}

std::vector<std::string> TrackerAdapter::StageNames() const { return Stages(); }
std::vector<std::string> TrackerAdapter::CounterNames() const { return Counters(); }
std::string TrackerAdapter::Description() const { return description_; }

sim::TrackerFactory RealTrackerFactory() {
  auto forests = std::make_shared<ForestCache>();
  return [forests](const sim::TrackerRequest& request) -> std::unique_ptr<sim::TrackerUnderTest> {
    const tracker::TrackerConfig config = TrackerConfigForRequest(request);
    try {
      std::shared_ptr<const tracker::DecisionForest> forest;
      if (config.detection.mode == tracker::TrackerMode::kLateFusion) {
        const std::string path = config.detection.forest_path.empty()
                                     ? DefaultForestPath()
                                     : config.detection.forest_path;
        try {
          forest = forests->Get(path);
        } catch (const std::invalid_argument& error) {
          throw std::invalid_argument(
              std::string(error.what()) +
              " (late_fusion needs a forest: bash ci/forest.sh trains the default one, or set "
              "--tracker forest=PATH, or --tracker mode=depth_only)");
        }
      }
      return std::make_unique<TrackerAdapter>(request.intrinsics, config, std::move(forest));
    } catch (const std::invalid_argument& error) {
      throw sim::InputError(request.scenario_file + ": tracker: " + error.what());
    }
  };
}

}  // namespace handloop::adapter

#include "sim/soak.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>

#include "sim/faults.h"
#include "sim/harness.h"
#include "sim/harness_metrics.h"
#include "sim/input_error.h"
#include "sim/motion.h"
#include "sim/simulated_camera.h"

namespace handloop::sim {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsBetween(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

// The mean of a field over frames [first, last).
template <typename F>
double MeanOver(const std::vector<SoakFrame>& frames, int first, int last, F field) {
  double sum = 0.0;
  int count = 0;
  for (int i = std::max(first, 0); i < last && i < static_cast<int>(frames.size()); ++i) {
    const double value = field(frames[i]);
    if (!std::isfinite(value)) continue;
    sum += value;
    ++count;
  }
  return count == 0 ? std::numeric_limits<double>::quiet_NaN() : sum / count;
}

void Summarize(const SoakOptions& options, SoakResult* result) {
  const std::vector<SoakFrame>& frames = result->frames;
  const int n = static_cast<int>(frames.size());
  const int warm = result->warmup_frames;
  const int tenth = std::max(1, n / 10);
  result->rss_start_mb = frames.front().rss_mb;
  result->rss_warm_mb = frames[warm - 1].rss_mb;
  result->rss_end_mb = frames.back().rss_mb;
  double max_all = 0.0, max_after = 0.0;
  for (int i = 0; i < n; ++i) {
    max_all = std::max<double>(max_all, frames[i].rss_mb);
    if (i >= warm) max_after = std::max<double>(max_after, frames[i].rss_mb);
  }
  result->rss_max_mb = max_all;
  result->rss_growth_mb = std::max(0.0, max_after - result->rss_warm_mb);
  // Only delivered frames were tracked; a dropped one has no tracker time.
  const auto tracked = [](const SoakFrame& f, double value) {
    return f.delivered ? value : std::numeric_limits<double>::quiet_NaN();
  };
  const auto tracker_ms = [&](const SoakFrame& f) { return tracked(f, f.tracker_ms); };
  const auto frame_ms = [&](const SoakFrame& f) { return tracked(f, f.frame_ms); };
  const auto evaluations = [&](const SoakFrame& f) {
    return tracked(f, static_cast<double>(f.evaluations));
  };
  result->tracker_ms_first = MeanOver(frames, warm, warm + tenth, tracker_ms);
  result->tracker_ms_last = MeanOver(frames, n - tenth, n, tracker_ms);
  result->frame_ms_first = MeanOver(frames, warm, warm + tenth, frame_ms);
  result->frame_ms_last = MeanOver(frames, n - tenth, n, frame_ms);
  result->evaluations_first = MeanOver(frames, warm, warm + tenth, evaluations);
  result->evaluations_last = MeanOver(frames, n - tenth, n, evaluations);
  result->time_drift = result->tracker_ms_last / result->tracker_ms_first - 1.0;
  result->tip_error_mm_mean =
      MeanOver(frames, 0, n, [](const SoakFrame& f) { return f.tip_error_mm; });
  result->frames_lost = static_cast<int>(
      std::count_if(frames.begin(), frames.end(), [](const SoakFrame& f) { return f.lost; }));
  result->rss_flat = result->rss_growth_mb <= options.rss_growth_bound_mb;
  result->time_flat = result->time_drift <= options.time_drift_bound;
}

}  // namespace

double ResidentMemoryMb() {
  std::ifstream statm("/proc/self/statm");
  long size_pages = 0, resident_pages = 0;
  if (!(statm >> size_pages >> resident_pages)) return 0.0;
  return static_cast<double>(resident_pages) * static_cast<double>(sysconf(_SC_PAGESIZE)) /
         (1024.0 * 1024.0);
}

SoakResult RunSoak(const Scenario& scenario, const HandRig& rig, TrackerUnderTest* tracker,
                   const SoakOptions& options) {
  if (options.frames < 10) throw InputError("--frames: at least 10 frames");
  if (options.warmup_frames < 0 || options.warmup_frames >= options.frames) {
    throw InputError("--warmup-frames: must lie in [0, frames)");
  }
  const Clock::time_point start = Clock::now();
  SoakResult result;
  result.warmup_frames =
      options.warmup_frames > 0 ? options.warmup_frames : std::max(1, options.frames / 10);
  result.frames.resize(options.frames);
  const int count = scenario.FrameCount();
  const ScenarioScene scene(scenario);
  SimulatedCamera camera(rig, scenario.camera.intrinsics, scenario.sensor.profile.parameters,
                         scenario.seed, options.threads);
  CapturedFrame captured;
  const std::string description = tracker->Description();
  for (int i = 0; i < options.frames; ++i) {
    const Clock::time_point frame_start = Clock::now();
    const int frame = i % count;
    const double time = scenario.FrameTime(frame);
    const auto scene_at = [&scene, &scenario, frame](double t) {
      SceneState state = scene.At(t);
      ApplySceneFaults(scenario.faults, frame, &state);
      return state;
    };
    camera.Capture(scene_at, static_cast<std::uint32_t>(i), time, &captured);
    ApplySensorFaults(scenario.faults, scenario.seed, frame, &captured.sensor);
    SoakFrame& record = result.frames[i];
    record.delivered = captured.sensor.delivered;
    record.tip_error_mm = std::numeric_limits<float>::quiet_NaN();
    if (record.delivered) {
      // The soak's own timeline: timestamps keep increasing across motion restarts.
      const double timestamp = captured.sensor.timestamp + (i - frame) / scenario.fps;
      const TrackerOutput output = tracker->Track(captured.sensor.depth, timestamp);
      CheckTrackerOutput(output, description, i);
      record.tracker_ms = static_cast<float>(output.total_ms);
      record.lost = output.status == kStatusLost;
      const auto evaluations = output.counters.find("evaluations");
      if (evaluations != output.counters.end()) record.evaluations = evaluations->second;
      if (output.has_pose) {
        record.tip_error_mm = static_cast<float>(MeanKeypointError(
            output.keypoints, captured.truth.keypoints_camera, FingertipKeypoints()));
      }
    }
    record.frame_ms = static_cast<float>(MillisecondsBetween(frame_start, Clock::now()));
    record.rss_mb = static_cast<float>(ResidentMemoryMb());
  }
  Summarize(options, &result);
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace handloop::sim

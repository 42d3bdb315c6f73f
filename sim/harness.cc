#include "sim/harness.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "sim/faults.h"
#include "sim/motion.h"
#include "sim/simulated_camera.h"
#include "sim/skinning.h"

namespace handloop::sim {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsBetween(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

// The truth of a frame the realtime clock skipped without simulating it: the same
// skeleton the renderer poses.
std::array<Eigen::Vector3d, kNumKeypoints> TruthAt(const HandRig& rig, const SceneState& scene) {
  return Keypoints(PoseSkeleton(rig, scene.hand_pose, scene.camera_from_world));
}

class Loop {
 public:
  Loop(const Scenario& scenario, const HandRig& rig, TrackerUnderTest* tracker,
       const HarnessOptions& options)
      : scenario_(scenario),
        rig_(rig),
        tracker_(tracker),
        scene_(scenario),
        camera_(rig, scenario.camera.intrinsics, scenario.sensor.profile.parameters, scenario.seed,
                options.threads),
        description_(tracker->Description()) {}

  // Simulates frame i into record (truth, delivery) and returns the depth.
  const CapturedFrame& Simulate(int i, FrameRecord* record) {
    record->frame = i;
    record->time_s = scenario_.FrameTime(i);
    const auto scene_at = [this, i](double t) {
      SceneState scene = scene_.At(t);
      ApplySceneFaults(scenario_.faults, i, &scene);
      return scene;
    };
    camera_.Capture(scene_at, static_cast<std::uint32_t>(i), record->time_s, &captured_);
    // Between the sensor and the tracker: the truth (above) knows nothing of them.
    ApplySensorFaults(scenario_.faults, scenario_.seed, i, &captured_.sensor);
    record->truth = captured_.truth.keypoints_camera;
    record->delivered = captured_.sensor.delivered;
    record->timestamp_s = captured_.sensor.timestamp;
    return captured_;
  }

  void Track(const CapturedFrame& captured, FrameRecord* record) {
    record->output = tracker_->Track(captured.sensor.depth, captured.sensor.timestamp);
    CheckTrackerOutput(record->output, description_, record->frame);
    record->tracked = true;
  }

  void Deterministic(ScenarioRun* run) {
    for (FrameRecord& record : run->frames) {
      const CapturedFrame& captured = Simulate(record.frame, &record);
      if (!record.delivered) continue;
      const Clock::time_point start = Clock::now();
      Track(captured, &record);
      record.latency_ms = MillisecondsBetween(start, Clock::now());
    }
  }

  void Realtime(ScenarioRun* run) {
    const int count = static_cast<int>(run->frames.size());
    bool started = false;
    Clock::time_point start;  // wall time of frame 0's delivery
    auto delivery = [&](int i) {
      return start + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(scenario_.FrameTime(i)));
    };
    Clock::time_point idle_since;
    int i = 0;
    while (i < count) {
      FrameRecord& record = run->frames[i];
      const CapturedFrame& captured = Simulate(i, &record);
      const Clock::time_point simulated = Clock::now();
      if (!started) {
        // The sensor clock starts when its first frame is ready.
        start = simulated;
        idle_since = simulated;
        started = true;
      }
      ++i;
      if (!record.delivered) continue;
      const Clock::time_point delivered = delivery(record.frame);
      if (simulated > delivered) ++run->late_simulations;
      std::this_thread::sleep_until(delivered);
      const Clock::time_point ready = std::max(delivered, simulated);
      Track(captured, &record);
      const Clock::time_point done = Clock::now();
      record.latency_ms = MillisecondsBetween(ready, done);
      idle_since = done;
      // Frames that arrive before the tracker is idle again are lost to it: not
      // simulated, only their truth is kept.
      while (i < count && delivery(i) < idle_since) {
        FrameRecord& skipped = run->frames[i];
        skipped.frame = i;
        skipped.time_s = scenario_.FrameTime(i);
        skipped.timestamp_s = skipped.time_s;
        skipped.delivered = true;
        skipped.dropped_busy = true;
        SceneState scene = scene_.At(skipped.time_s);
        ApplySceneFaults(scenario_.faults, i, &scene);
        skipped.truth = TruthAt(rig_, scene);
        ++i;
      }
    }
  }

 private:
  const Scenario& scenario_;
  const HandRig& rig_;
  TrackerUnderTest* tracker_;
  ScenarioScene scene_;
  SimulatedCamera camera_;
  CapturedFrame captured_;
  std::string description_;
};

}  // namespace

// A tracker that breaks the contract is a bug on its side: say so plainly.
void CheckTrackerOutput(const TrackerOutput& output, const std::string& description, int frame) {
  const std::string& status = output.status;
  if (status != kStatusTracking && status != kStatusLost && status != kStatusReinitialized) {
    throw std::logic_error(description + ": frame " + std::to_string(frame) + ": unknown status '" +
                           status + "'");
  }
  if (!output.has_pose) return;
  for (const Eigen::Vector3d& keypoint : output.keypoints) {
    if (!keypoint.allFinite()) {
      throw std::logic_error(description + ": frame " + std::to_string(frame) +
                             ": keypoints are not finite");
    }
  }
}

const char* ClockModeName(ClockMode mode) {
  return mode == ClockMode::kRealtime ? "realtime" : "deterministic";
}

std::unique_ptr<TrackerUnderTest> MakeScenarioTracker(const Scenario& scenario,
                                                      const TrackerFactory& factory,
                                                      const HarnessOptions& options) {
  TrackerRequest request;
  request.intrinsics = scenario.camera.intrinsics;
  request.scenario_file = scenario.source.file;
  request.overrides = scenario.tracker;
  request.override_lines = scenario.tracker_lines;
  request.command_line_overrides = options.tracker_overrides;
  request.threads = options.threads;
  std::unique_ptr<TrackerUnderTest> tracker = factory(request);
  if (!tracker) throw std::logic_error("the tracker factory returned no tracker");
  return tracker;
}

ScenarioRun RunScenario(const Scenario& scenario, const HandRig& rig, TrackerUnderTest* tracker,
                        const HarnessOptions& options) {
  const Clock::time_point start = Clock::now();
  ScenarioRun run;
  run.clock = options.clock;
  run.stage_names = tracker->StageNames();
  run.counter_names = tracker->CounterNames();
  run.tracker_description = tracker->Description();
  run.faults = scenario.faults;
  run.frames.resize(scenario.FrameCount());
  for (size_t i = 0; i < run.frames.size(); ++i) run.frames[i].frame = static_cast<int>(i);
  Loop loop(scenario, rig, tracker, options);
  if (options.clock == ClockMode::kRealtime) {
    loop.Realtime(&run);
  } else {
    loop.Deterministic(&run);
  }
  run.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return run;
}

}  // namespace handloop::sim

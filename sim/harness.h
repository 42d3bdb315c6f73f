// The closed loop: a scenario's scene is rendered and measured frame by frame, each
// delivered depth frame goes to the tracker under test, and what comes back is kept
// next to the ground truth for the evaluator (sim/harness_metrics.h).
//
// The tracker sees only what the camera delivers (sim/tracker_interface.h): the
// sensor's depth, the intrinsics (at construction) and the timestamp. Frames the
// sensor drops are not passed on. Ground truth stays on this side.
//
// Clock modes (sim/HARNESS.md):
//  - deterministic (default, used for verdicts): every delivered frame is tracked, in
//    order, however long it takes. Everything but the wall-clock timings is a pure
//    function of the scenario and the tracker, whatever the thread count.
//  - realtime: frame i is delivered at wall time start + i / fps. The tracker takes a
//    frame only if it is idle when the frame arrives; frames that arrive while it is
//    busy are dropped, as with a real camera. Capture-to-pose latency is recorded.
#ifndef HANDLOOP_SIM_HARNESS_H_
#define HANDLOOP_SIM_HARNESS_H_

#include <array>
#include <string>
#include <vector>

#include "sim/hand_rig.h"
#include "sim/scenario.h"
#include "sim/tracker_interface.h"

namespace handloop::sim {

enum class ClockMode { kDeterministic, kRealtime };
const char* ClockModeName(ClockMode mode);

struct HarnessOptions {
  ClockMode clock = ClockMode::kDeterministic;
  int threads = 1;  // renderer, sensor and (TrackerRequest::threads) tracker
  std::vector<std::string> tracker_overrides;  // KEY=VALUE, after the scenario's own
};

// One scenario frame: the truth always, the tracker's output if it was tracked.
struct FrameRecord {
  int frame = 0;
  double time_s = 0.0;        // true capture time, frame / fps
  double timestamp_s = 0.0;   // as the sensor reported it
  bool delivered = false;     // false: the sensor dropped it
  bool tracked = false;       // delivered and given to the tracker
  bool dropped_busy = false;  // realtime: delivered while the tracker was busy
  // Whether truth holds ground truth: always in the closed loop; recorded sequences
  // (sim/recording.h) may have unannotated frames, or only fingertips (the rest NaN).
  bool annotated = true;
  std::array<Eigen::Vector3d, kNumKeypoints> truth;  // camera frame, mm
  TrackerOutput output;                              // valid if tracked
  // Wall-clock ms from delivery (realtime: the delivery instant, or the end of its
  // simulation if that was later; deterministic: the call) to the returned pose.
  double latency_ms = 0.0;
};

struct ScenarioRun {
  ClockMode clock = ClockMode::kDeterministic;
  std::vector<FrameRecord> frames;  // every scenario frame, in order
  std::vector<std::string> stage_names;
  std::vector<std::string> counter_names;
  std::string tracker_description;
  std::vector<Fault> faults;  // the scenario's, for the fault metrics
  // Realtime: frames whose simulation finished after their delivery instant (the
  // simulator, not the tracker, was late; their latency is measured from the end of
  // the simulation).
  int late_simulations = 0;
  double wall_s = 0.0;
};

// The tracker the factory builds for this scenario (so callers can check criteria
// against its stage and counter names before running).
std::unique_ptr<TrackerUnderTest> MakeScenarioTracker(const Scenario& scenario,
                                                      const TrackerFactory& factory,
                                                      const HarnessOptions& options);

// Runs the scenario with a tracker made by MakeScenarioTracker. The rig must be the
// scenario's hand (sim/scenario_rig.h). Throws InputError for bad input (tracker
// overrides, sensor parameters); a tracker's own exceptions pass through.
ScenarioRun RunScenario(const Scenario& scenario, const HandRig& rig, TrackerUnderTest* tracker,
                        const HarnessOptions& options);

// Throws std::logic_error (naming the tracker and frame) for an output that breaks the
// interface's contract: an unknown status, or non-finite keypoints with a pose.
void CheckTrackerOutput(const TrackerOutput& output, const std::string& description, int frame);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_HARNESS_H_

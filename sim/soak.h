// Soak: one long closed-loop run (tens of thousands of frames) that watches the
// process's resident memory and the tracker's time per frame, to show neither grows
// with the number of frames (sim/HARNESS.md, "Soak").
//
// Unlike RunScenario it keeps no per-frame record of keypoints, only a few numbers per
// frame, so the harness's own bookkeeping does not grow the memory it measures. Frame
// i is the scenario's frame i modulo its frame count (the motion restarts; the noise
// does not repeat: the sensor is seeded by i), with the scenario's faults.
#ifndef HANDLOOP_SIM_SOAK_H_
#define HANDLOOP_SIM_SOAK_H_

#include <cstdint>
#include <string>
#include <vector>

#include "sim/hand_rig.h"
#include "sim/scenario.h"
#include "sim/tracker_interface.h"

namespace handloop::sim {

struct SoakOptions {
  int frames = 20000;
  int threads = 1;  // renderer and sensor (the tracker's are its factory's)
  // Frames before the memory reference is taken (allocators and caches settle);
  // 0: a tenth of the frames.
  int warmup_frames = 0;
  // The verdicts: resident memory after warm-up may exceed its value at the end of
  // warm-up by at most this much; the mean tracker time of the last tenth of the
  // frames may exceed that of the tenth after warm-up by at most this fraction.
  double rss_growth_bound_mb = 16.0;
  double time_drift_bound = 0.25;
};

struct SoakFrame {
  float tracker_ms = 0.0f;       // the tracker's own total (wall clock)
  float frame_ms = 0.0f;         // simulation and tracking (wall clock)
  float rss_mb = 0.0f;           // resident memory after the frame
  float tip_error_mm = 0.0f;     // NaN when not scored (dropped, or no pose yet)
  std::int64_t evaluations = 0;  // the `evaluations` counter (deterministic work)
  bool delivered = false;
  bool lost = false;
};

struct SoakResult {
  std::vector<SoakFrame> frames;
  int warmup_frames = 0;
  double rss_start_mb = 0.0;   // after the first frame
  double rss_warm_mb = 0.0;    // at the end of warm-up: the reference
  double rss_end_mb = 0.0;     // after the last frame
  double rss_max_mb = 0.0;     // over the run
  double rss_growth_mb = 0.0;  // max after warm-up minus the reference
  // Means over the tenth of the frames after warm-up and over the last tenth.
  double tracker_ms_first = 0.0, tracker_ms_last = 0.0;
  double frame_ms_first = 0.0, frame_ms_last = 0.0;
  double evaluations_first = 0.0, evaluations_last = 0.0;
  double time_drift = 0.0;  // tracker_ms_last / tracker_ms_first - 1
  int frames_lost = 0;
  double tip_error_mm_mean = 0.0;
  bool rss_flat = false;   // rss_growth_mb <= bound: the gating verdict
  bool time_flat = false;  // time_drift <= bound: wall clock, reported only
  double wall_s = 0.0;
};

// The resident set of this process in MB (/proc/self/statm), 0 where unavailable.
double ResidentMemoryMb();

// Runs the soak; options.frames >= 10. The tracker must be MakeScenarioTracker's for
// this scenario. Throws InputError for bad options, std::logic_error for a tracker
// output that breaks the interface (a NaN pose).
SoakResult RunSoak(const Scenario& scenario, const HandRig& rig, TrackerUnderTest* tracker,
                   const SoakOptions& options);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_SOAK_H_

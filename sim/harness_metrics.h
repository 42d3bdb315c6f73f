// Scores a closed-loop run (sim/harness.h) against its ground truth. sim/HARNESS.md
// documents every metric; the short version:
//
// Which frames are scored: every tracked frame (delivered by the sensor and given to
// the tracker). A frame whose output has a pose is scored with the keypoints it
// returned, whatever its status: a lost frame is scored with the pose the tracker
// reports for it (the real tracker holds its last pose), so losing the hand costs
// accuracy. A tracked frame without a pose is scored with the last pose the tracker
// did return; before its first pose it is not scored (frames_without_pose counts it).
// A recorded frame without annotations (FrameRecord::annotated) is not scored; NaN
// truth keypoints (fingertip-only annotations) leave the keypoint errors, the jitter
// and the speeds out of the frames they miss.
// Frames the sensor dropped (frames_dropped_sensor) and, in realtime mode, frames
// that arrived while the tracker was busy (frames_dropped_busy) are not scored.
//
//  tip_error_mm_{mean,median,max}       per frame: mean Euclidean error of the 5 tips
//  keypoint_error_mm_{mean,median,max}  per frame: mean error of all 21 keypoints
//  pct_frames_tip_error_below_mm.{15,20,25,30}  % of scored frames, error < bound
//  frames, frames_tracked, frames_scored, frames_without_pose,
//  frames_dropped_sensor, frames_dropped_busy
//  frames_lost            tracked frames with status `lost`
//  loss_events            runs of consecutive lost tracked frames
//  loss_events_unrecovered  of them, those still lost at the end
//  recovery_frames_{max,mean}  per event, scenario frames from its first lost frame to
//                         the next tracked frame that is not lost (to the end if none);
//                         0 without events
//  jitter_mm_per_frame2   estimate_accel - truth_accel, where X_accel is the mean over
//                         every triple of consecutive frames tracked with a pose, and
//                         over the 21 keypoints, of |p[i+1] - 2 p[i] + p[i-1]| (mm per
//                         frame squared): > 0 means the estimate shakes more than the
//                         hand moves
//  tip_speed_m_per_s_{p50,p95}  ground-truth fingertip speed, camera frame, over every
//                         pair of consecutive scenario frames and the 5 tips
//  tracker_ms_{mean,p50,p95,p99,max}  the tracker's total time per tracked frame
//  stage_ms_{p50,p95,max}.STAGE     per stage
//  latency_ms_{p50,p95,max}  capture to pose (deterministic: the Track call)
//  counters_total.NAME, counters_per_frame_{mean,max}.NAME  deterministic work
//  fault_frames           frames inside any fault's range (sim/faults.h)
//  fault_recovery_frames_max  per fault, scenario frames from its RecoveryStart() to
//                         its recovery frame: the first tracked frame not lost with a
//                         tip error below kRecoveredTipErrorMm (to the end if none);
//                         0 without faults
//  faults_unrecovered     faults without a recovery frame
//  fault_frames_lost      lost tracked frames from a fault's first frame to its recovery
//  tip_error_mm_after_faults_mean  the tip error mean of scored frames from the last
//                         recovery on (every scored frame without faults)
// Percentiles interpolate linearly between order statistics (p50 = the median);
// a statistic of no samples is NaN (null in JSON; a criterion on it fails).
//
// output_hash: FNV-1a 64 over every tracked frame's deterministic output, in frame
// order: frame index, status, has_pose, keypoint bit patterns (with a pose), counters
// in name order. Never timings: the same scenario and tracker give the same hash on
// any run and thread count.
#ifndef HANDLOOP_SIM_HARNESS_METRICS_H_
#define HANDLOOP_SIM_HARNESS_METRICS_H_

#include <map>
#include <string>
#include <vector>

#include "sim/harness.h"

namespace handloop::sim {

// The tip error under which a tracker has recovered from a fault: the widest bound of
// the paper's table 1.
inline constexpr double kRecoveredTipErrorMm = 30.0;

struct FrameScore {
  bool scored = false;
  double tip_error_mm = 0.0;
  double keypoint_error_mm = 0.0;
};

struct ScenarioMetrics {
  // Flat names, an object's entries as NAME.KEY ("pct_frames_tip_error_below_mm.20",
  // "stage_ms_p95.optimization"), as criteria address them.
  std::map<std::string, double> values;
  std::string output_hash;         // "fnv1a64:" and 16 hex digits
  std::vector<FrameScore> frames;  // per scenario frame
};

// Every metric name ComputeMetrics gives for a tracker with these stages and counters.
std::vector<std::string> MetricNames(const std::vector<std::string>& stage_names,
                                     const std::vector<std::string>& counter_names);

// Metrics measured on the wall clock (not deterministic): criteria on them never gate.
bool IsWallClockMetric(const std::string& name);

// fps: the scenario's (for speeds).
ScenarioMetrics ComputeMetrics(const ScenarioRun& run, double fps);

// Linear interpolation between order statistics; NaN for no values. q in [0, 1].
double Percentile(std::vector<double> values, double q);

// Mean Euclidean distance over the given keypoints.
double MeanKeypointError(const std::array<Eigen::Vector3d, kNumKeypoints>& estimate,
                         const std::array<Eigen::Vector3d, kNumKeypoints>& truth,
                         const std::vector<int>& keypoints);

// The five fingertips in the DESIGN.md order.
const std::vector<int>& FingertipKeypoints();

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_HARNESS_METRICS_H_

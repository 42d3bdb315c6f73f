#include "sim/harness_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>

#include "sim/internal/fnv1a.h"

namespace handloop::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kErrorBounds[] = {"15", "20", "25", "30"};

std::vector<int> AllKeypoints() {
  std::vector<int> all(kNumKeypoints);
  std::iota(all.begin(), all.end(), 0);
  return all;
}

double Mean(const std::vector<double>& values) {
  if (values.empty()) return kNaN;
  double sum = 0.0;
  for (double value : values) sum += value;  // fixed order: deterministic
  return sum / static_cast<double>(values.size());
}

double Max(const std::vector<double>& values) {
  if (values.empty()) return kNaN;
  return *std::max_element(values.begin(), values.end());
}

std::string OutputHash(const ScenarioRun& run) {
  internal::Fnv1a64 hash;
  for (const FrameRecord& record : run.frames) {
    if (!record.tracked) continue;
    const TrackerOutput& output = record.output;
    hash.U64(static_cast<std::uint64_t>(record.frame));
    hash.Text(output.status);
    hash.U64(output.has_pose ? 1 : 0);
    if (output.has_pose) {
      for (const Eigen::Vector3d& keypoint : output.keypoints) {
        for (int axis = 0; axis < 3; ++axis) hash.Double(keypoint[axis]);
      }
    }
    for (const std::string& name : run.counter_names) {
      const auto found = output.counters.find(name);
      hash.Text(name);
      hash.U64(static_cast<std::uint64_t>(found == output.counters.end() ? 0 : found->second));
    }
  }
  return hash.Hex();
}

// The mean |second difference| over the 21 keypoints of one triple.
double MeanAcceleration(const std::array<Eigen::Vector3d, kNumKeypoints>& before,
                        const std::array<Eigen::Vector3d, kNumKeypoints>& at,
                        const std::array<Eigen::Vector3d, kNumKeypoints>& after) {
  double sum = 0.0;
  for (int k = 0; k < kNumKeypoints; ++k) sum += (after[k] - 2.0 * at[k] + before[k]).norm();
  return sum / kNumKeypoints;
}

void AddLossMetrics(const ScenarioRun& run, std::map<std::string, double>* values) {
  const int count = static_cast<int>(run.frames.size());
  int lost_frames = 0;
  int unrecovered = 0;
  std::vector<double> recoveries;
  int event_start = -1;  // first frame of the current loss event, -1 if none
  for (const FrameRecord& record : run.frames) {
    if (!record.tracked) continue;
    const bool lost = record.output.status == kStatusLost;
    if (lost) {
      ++lost_frames;
      if (event_start < 0) event_start = record.frame;
    } else if (event_start >= 0) {
      recoveries.push_back(record.frame - event_start);
      event_start = -1;
    }
  }
  if (event_start >= 0) {
    ++unrecovered;
    recoveries.push_back(count - event_start);
  }
  (*values)["frames_lost"] = lost_frames;
  (*values)["loss_events"] = static_cast<double>(recoveries.size());
  (*values)["loss_events_unrecovered"] = unrecovered;
  (*values)["recovery_frames_max"] = recoveries.empty() ? 0.0 : Max(recoveries);
  (*values)["recovery_frames_mean"] = recoveries.empty() ? 0.0 : Mean(recoveries);
}

void AddJitter(const ScenarioRun& run, std::map<std::string, double>* values) {
  std::vector<double> estimate;
  std::vector<double> truth;
  auto posed = [](const FrameRecord& record) { return record.tracked && record.output.has_pose; };
  for (size_t i = 1; i + 1 < run.frames.size(); ++i) {
    const FrameRecord& before = run.frames[i - 1];
    const FrameRecord& at = run.frames[i];
    const FrameRecord& after = run.frames[i + 1];
    if (!posed(before) || !posed(at) || !posed(after)) continue;
    const double truth_accel = MeanAcceleration(before.truth, at.truth, after.truth);
    if (!std::isfinite(truth_accel)) continue;  // not annotated, or not every keypoint
    estimate.push_back(
        MeanAcceleration(before.output.keypoints, at.output.keypoints, after.output.keypoints));
    truth.push_back(truth_accel);
  }
  (*values)["estimate_accel_mm_per_frame2"] = Mean(estimate);
  (*values)["truth_accel_mm_per_frame2"] = Mean(truth);
  (*values)["jitter_mm_per_frame2"] = Mean(estimate) - Mean(truth);
}

void AddTipSpeed(const ScenarioRun& run, double fps, std::map<std::string, double>* values) {
  std::vector<double> speeds;
  for (size_t i = 1; i < run.frames.size(); ++i) {
    for (int tip : FingertipKeypoints()) {
      const double mm_per_frame = (run.frames[i].truth[tip] - run.frames[i - 1].truth[tip]).norm();
      if (std::isfinite(mm_per_frame)) speeds.push_back(mm_per_frame * fps / 1000.0);
    }
  }
  (*values)["tip_speed_m_per_s_p50"] = Percentile(speeds, 0.5);
  (*values)["tip_speed_m_per_s_p95"] = Percentile(speeds, 0.95);
}

void AddTimings(const ScenarioRun& run, std::map<std::string, double>* values) {
  std::vector<double> total;
  std::vector<double> latency;
  std::map<std::string, std::vector<double>> stages;
  std::map<std::string, std::vector<double>> counters;
  for (const FrameRecord& record : run.frames) {
    if (!record.tracked) continue;
    total.push_back(record.output.total_ms);
    latency.push_back(record.latency_ms);
    for (const std::string& name : run.stage_names) {
      const auto found = record.output.stage_ms.find(name);
      stages[name].push_back(found == record.output.stage_ms.end() ? 0.0 : found->second);
    }
    for (const std::string& name : run.counter_names) {
      const auto found = record.output.counters.find(name);
      counters[name].push_back(
          found == record.output.counters.end() ? 0.0 : static_cast<double>(found->second));
    }
  }
  (*values)["tracker_ms_mean"] = Mean(total);
  (*values)["tracker_ms_p50"] = Percentile(total, 0.5);
  (*values)["tracker_ms_p95"] = Percentile(total, 0.95);
  (*values)["tracker_ms_p99"] = Percentile(total, 0.99);
  (*values)["tracker_ms_max"] = Max(total);
  (*values)["latency_ms_p50"] = Percentile(latency, 0.5);
  (*values)["latency_ms_p95"] = Percentile(latency, 0.95);
  (*values)["latency_ms_max"] = Max(latency);
  for (const std::string& name : run.stage_names) {
    (*values)["stage_ms_p50." + name] = Percentile(stages[name], 0.5);
    (*values)["stage_ms_p95." + name] = Percentile(stages[name], 0.95);
    (*values)["stage_ms_max." + name] = Max(stages[name]);
  }
  for (const std::string& name : run.counter_names) {
    const std::vector<double>& per_frame = counters[name];
    double sum = 0.0;
    for (double value : per_frame) sum += value;
    (*values)["counters_total." + name] = sum;
    (*values)["counters_per_frame_mean." + name] = Mean(per_frame);
    (*values)["counters_per_frame_max." + name] = Max(per_frame);
  }
}

// Per fault (sim/faults.h): its recovery frame is the first tracked frame from its
// RecoveryStart() on that is not lost and has a tip error below kRecoveredTipErrorMm.
void AddFaultMetrics(const ScenarioRun& run, ScenarioMetrics* metrics) {
  std::map<std::string, double>& values = metrics->values;
  const int count = static_cast<int>(run.frames.size());
  std::vector<bool> in_fault(count, false);
  std::vector<bool> lost_in_fault(count, false);
  std::vector<double> recoveries;
  int unrecovered = 0;
  int settled_from = 0;  // scored frames from here on are after every recovery
  for (const Fault& fault : run.faults) {
    for (int i = fault.first_frame; i <= fault.last_frame && i < count; ++i) in_fault[i] = true;
    int recovered = -1;
    for (int i = std::max(fault.RecoveryStart(), 0); i < count && recovered < 0; ++i) {
      const FrameRecord& record = run.frames[i];
      const FrameScore& score = metrics->frames[i];
      if (record.tracked && record.output.status != kStatusLost && score.scored &&
          score.tip_error_mm < kRecoveredTipErrorMm) {
        recovered = i;
      }
    }
    const int end = recovered < 0 ? count : recovered;
    for (int i = std::max(fault.first_frame, 0); i < end; ++i) {
      if (run.frames[i].tracked && run.frames[i].output.status == kStatusLost) {
        lost_in_fault[i] = true;
      }
    }
    if (recovered < 0) ++unrecovered;
    recoveries.push_back(end - fault.RecoveryStart());
    settled_from = std::max(settled_from, end);
  }
  std::vector<double> settled;
  for (int i = settled_from; i < count; ++i) {
    if (metrics->frames[i].scored) settled.push_back(metrics->frames[i].tip_error_mm);
  }
  values["fault_frames"] = static_cast<double>(std::count(in_fault.begin(), in_fault.end(), true));
  values["fault_frames_lost"] =
      static_cast<double>(std::count(lost_in_fault.begin(), lost_in_fault.end(), true));
  values["fault_recovery_frames_max"] = recoveries.empty() ? 0.0 : Max(recoveries);
  values["faults_unrecovered"] = unrecovered;
  values["tip_error_mm_after_faults_mean"] = Mean(settled);
}

}  // namespace

const std::vector<int>& FingertipKeypoints() {
  static const std::vector<int> tips = {4, 8, 12, 16, 20};
  return tips;
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] + fraction * (values[above] - values[below]);
}

double MeanKeypointError(const std::array<Eigen::Vector3d, kNumKeypoints>& estimate,
                         const std::array<Eigen::Vector3d, kNumKeypoints>& truth,
                         const std::vector<int>& keypoints) {
  double sum = 0.0;
  for (int k : keypoints) sum += (estimate[k] - truth[k]).norm();
  return sum / static_cast<double>(keypoints.size());
}

std::vector<std::string> MetricNames(const std::vector<std::string>& stage_names,
                                     const std::vector<std::string>& counter_names) {
  std::vector<std::string> names = {"frames",
                                    "frames_tracked",
                                    "frames_scored",
                                    "frames_without_pose",
                                    "frames_dropped_sensor",
                                    "frames_dropped_busy",
                                    "tip_error_mm_mean",
                                    "tip_error_mm_median",
                                    "tip_error_mm_max",
                                    "keypoint_error_mm_mean",
                                    "keypoint_error_mm_median",
                                    "keypoint_error_mm_max",
                                    "frames_lost",
                                    "loss_events",
                                    "loss_events_unrecovered",
                                    "recovery_frames_max",
                                    "recovery_frames_mean",
                                    "jitter_mm_per_frame2",
                                    "estimate_accel_mm_per_frame2",
                                    "truth_accel_mm_per_frame2",
                                    "tip_speed_m_per_s_p50",
                                    "tip_speed_m_per_s_p95",
                                    "tracker_ms_mean",
                                    "tracker_ms_p50",
                                    "tracker_ms_p95",
                                    "tracker_ms_p99",
                                    "tracker_ms_max",
                                    "latency_ms_p50",
                                    "latency_ms_p95",
                                    "latency_ms_max",
                                    "fault_frames",
                                    "fault_frames_lost",
                                    "fault_recovery_frames_max",
                                    "faults_unrecovered",
                                    "tip_error_mm_after_faults_mean"};
  for (const char* bound : kErrorBounds) {
    names.push_back(std::string("pct_frames_tip_error_below_mm.") + bound);
  }
  for (const std::string& stage : stage_names) {
    for (const char* stat : {"stage_ms_p50.", "stage_ms_p95.", "stage_ms_max."}) {
      names.push_back(stat + stage);
    }
  }
  for (const std::string& counter : counter_names) {
    for (const char* stat :
         {"counters_total.", "counters_per_frame_mean.", "counters_per_frame_max."}) {
      names.push_back(stat + counter);
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool IsWallClockMetric(const std::string& name) {
  for (const char* prefix : {"tracker_ms_", "stage_ms_", "latency_ms_", "frames_dropped_busy"}) {
    if (name.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

ScenarioMetrics ComputeMetrics(const ScenarioRun& run, double fps) {
  ScenarioMetrics metrics;
  std::map<std::string, double>& values = metrics.values;
  metrics.frames.resize(run.frames.size());
  static const std::vector<int> all = AllKeypoints();
  std::vector<double> tip_errors;
  std::vector<double> keypoint_errors;
  int tracked = 0, without_pose = 0, dropped_sensor = 0, dropped_busy = 0;
  const std::array<Eigen::Vector3d, kNumKeypoints>* last_pose = nullptr;
  for (size_t i = 0; i < run.frames.size(); ++i) {
    const FrameRecord& record = run.frames[i];
    if (!record.delivered) ++dropped_sensor;
    if (record.dropped_busy) ++dropped_busy;
    if (!record.tracked) continue;
    ++tracked;
    if (record.output.has_pose) last_pose = &record.output.keypoints;
    if (last_pose == nullptr) {
      ++without_pose;
      continue;
    }
    if (!record.annotated) continue;
    FrameScore& score = metrics.frames[i];
    score.scored = true;
    score.tip_error_mm = MeanKeypointError(*last_pose, record.truth, FingertipKeypoints());
    score.keypoint_error_mm = MeanKeypointError(*last_pose, record.truth, all);
    tip_errors.push_back(score.tip_error_mm);
    // Fingertip-only annotations (Dexter1) leave the other keypoints NaN.
    if (std::isfinite(score.keypoint_error_mm)) keypoint_errors.push_back(score.keypoint_error_mm);
  }
  values["frames"] = static_cast<double>(run.frames.size());
  values["frames_tracked"] = tracked;
  values["frames_scored"] = static_cast<double>(tip_errors.size());
  values["frames_without_pose"] = without_pose;
  values["frames_dropped_sensor"] = dropped_sensor;
  values["frames_dropped_busy"] = dropped_busy;
  values["tip_error_mm_mean"] = Mean(tip_errors);
  values["tip_error_mm_median"] = Percentile(tip_errors, 0.5);
  values["tip_error_mm_max"] = Max(tip_errors);
  values["keypoint_error_mm_mean"] = Mean(keypoint_errors);
  values["keypoint_error_mm_median"] = Percentile(keypoint_errors, 0.5);
  values["keypoint_error_mm_max"] = Max(keypoint_errors);
  for (const char* bound : kErrorBounds) {
    const double limit = std::stod(bound);
    const auto below = std::count_if(tip_errors.begin(), tip_errors.end(),
                                     [limit](double error) { return error < limit; });
    values[std::string("pct_frames_tip_error_below_mm.") + bound] =
        tip_errors.empty() ? kNaN : 100.0 * below / static_cast<double>(tip_errors.size());
  }
  AddLossMetrics(run, &values);
  AddJitter(run, &values);
  AddTipSpeed(run, fps, &values);
  AddTimings(run, &values);
  AddFaultMetrics(run, &metrics);
  metrics.output_hash = OutputHash(run);
  return metrics;
}

}  // namespace handloop::sim

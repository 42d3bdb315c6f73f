// The harness's machine-readable outputs: report.json (versioned; schema in
// sim/HARNESS.md) and frames.jsonl (one JSON object per scenario frame).
#ifndef HANDLOOP_SIM_HARNESS_REPORT_H_
#define HANDLOOP_SIM_HARNESS_REPORT_H_

#include <string>
#include <vector>

#include "sim/harness_evaluation.h"

namespace handloop::sim {

// Bumped on any change a reader of report.json has to know about.
inline constexpr int kReportSchemaVersion = 1;

struct BuildInfo {
  std::string git_commit;  // at configure time; "unknown" outside a git checkout
  std::string compiler;    // id and version
  std::string flags;       // the C++ flags of the build type, and the options added
  std::string build_type;
};
// The build of this library (configured by CMake).
BuildInfo CurrentBuildInfo();

struct MachineInfo {
  int cores = 0;          // hardware threads
  std::string cpu_model;  // /proc/cpuinfo "model name", "unknown" elsewhere
};
MachineInfo CurrentMachine();

struct ReportContext {
  std::string command;  // e.g. "run"
  ClockMode clock = ClockMode::kDeterministic;
  int threads = 1;
  std::vector<std::string> tracker_overrides;  // from the command line
  double wall_s = 0.0;
  // handloop suite --shard K/N: written as "shard": {"index": K, "count": N}; 0 = none.
  int shard_index = 0;
  int shard_count = 0;
};

// report.json's text: schema_version, tool, mode, threads, tracker_overrides, build,
// shard (only when sharded),
// machine, scenarios (name, file, expect, passed, as_expected, frames, tracker,
// metrics, criteria, wall_s) and summary (scenarios, passed, as_expected, unexpected,
// all_as_expected, wall_s). Non-finite numbers are null.
std::string ReportJson(const std::vector<ScenarioResult>& results, const ReportContext& context);

// frames.jsonl's text for one scenario: per frame `scenario`, `frame`, `time`,
// `timestamp`, `delivered`, `tracked`, `dropped_busy`, `truth_mm` (21 x 3), and when
// tracked: `status`, `has_pose`, `estimate_mm` (21 x 3, null without a pose), `pose`
// (the tracker's named pose parameters, if it gives them),
// `scored`, `tip_error_mm`, `keypoint_error_mm` (null unless scored), `tracker_ms`,
// `stage_ms`, `counters`, `latency_ms`.
std::string FramesJsonl(const ScenarioResult& result);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_HARNESS_REPORT_H_

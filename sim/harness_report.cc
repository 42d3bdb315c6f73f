#include "sim/harness_report.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "sim/internal/json_lines.h"

namespace handloop::sim {

// Defined in the configured build_info.cc (sim/CMakeLists.txt).
namespace internal {
extern const char* const kGitCommit;
extern const char* const kCompiler;
extern const char* const kCompileFlags;
extern const char* const kBuildType;
}  // namespace internal

namespace {

using internal::NumberOrNull;

using nlohmann::json;

json Keypoints(const std::array<Eigen::Vector3d, kNumKeypoints>& keypoints) {
  json list = json::array();
  for (const Eigen::Vector3d& keypoint : keypoints) {
    list.push_back({keypoint.x(), keypoint.y(), keypoint.z()});
  }
  return list;
}

// Flat NAME.KEY metrics become objects: {"pct_frames_tip_error_below_mm": {"20": ...}}.
json MetricsJson(const ScenarioMetrics& metrics) {
  json object = json::object();
  for (const auto& [name, value] : metrics.values) {
    const size_t dot = name.find('.');
    if (dot == std::string::npos) {
      object[name] = NumberOrNull(value);
    } else {
      object[name.substr(0, dot)][name.substr(dot + 1)] = NumberOrNull(value);
    }
  }
  object["output_hash"] = metrics.output_hash;
  return object;
}

json CriteriaJson(const std::vector<CriterionResult>& criteria) {
  json list = json::array();
  for (const CriterionResult& criterion : criteria) {
    json bound = json::object();
    if (criterion.min) bound["min"] = *criterion.min;
    if (criterion.max) bound["max"] = *criterion.max;
    list.push_back({{"metric", criterion.metric},
                    {"bound", bound},
                    {"value", NumberOrNull(criterion.value)},
                    {"passed", criterion.passed},
                    {"optional", criterion.optional},
                    {"where", criterion.where.Text()}});
  }
  return list;
}

json ScenarioJson(const ScenarioResult& result) {
  return {{"name", result.name},
          {"file", result.file},
          {"expect", result.expect_pass ? "pass" : "fail"},
          {"passed", result.passed},
          {"as_expected", result.as_expected},
          {"frames", result.run.frames.size()},
          {"tracker", result.run.tracker_description},
          {"metrics", MetricsJson(result.metrics)},
          {"criteria", CriteriaJson(result.criteria)},
          {"late_simulations", result.run.late_simulations},
          {"wall_s", result.run.wall_s}};
}

}  // namespace

BuildInfo CurrentBuildInfo() {
  BuildInfo info;
  info.git_commit = internal::kGitCommit[0] != '\0' ? internal::kGitCommit : "unknown";
  info.compiler = internal::kCompiler;
  info.flags = internal::kCompileFlags;
  info.build_type = internal::kBuildType;
  return info;
}

MachineInfo CurrentMachine() {
  MachineInfo info;
  info.cores = static_cast<int>(std::thread::hardware_concurrency());
  info.cpu_model = "unknown";
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    const size_t start = line.find_first_not_of(' ', colon + 1);
    if (start != std::string::npos) info.cpu_model = line.substr(start);
    break;
  }
  return info;
}

std::string ReportJson(const std::vector<ScenarioResult>& results, const ReportContext& context) {
  const BuildInfo build = CurrentBuildInfo();
  const MachineInfo machine = CurrentMachine();
  json scenarios = json::array();
  json unexpected = json::array();
  int passed = 0, as_expected = 0;
  for (const ScenarioResult& result : results) {
    scenarios.push_back(ScenarioJson(result));
    passed += result.passed ? 1 : 0;
    as_expected += result.as_expected ? 1 : 0;
    if (!result.as_expected) unexpected.push_back(result.name);
  }
  json report = {{"schema_version", kReportSchemaVersion},
                 {"tool", "handloop"},
                 {"command", context.command},
                 {"mode", ClockModeName(context.clock)},
                 {"threads", context.threads},
                 {"tracker_overrides", context.tracker_overrides},
                 {"build",
                  {{"git_commit", build.git_commit},
                   {"compiler", build.compiler},
                   {"flags", build.flags},
                   {"build_type", build.build_type}}},
                 {"machine", {{"cores", machine.cores}, {"cpu_model", machine.cpu_model}}},
                 {"scenarios", scenarios},
                 {"summary",
                  {{"scenarios", results.size()},
                   {"passed", passed},
                   {"as_expected", as_expected},
                   {"unexpected", unexpected},
                   {"all_as_expected", unexpected.empty()},
                   {"wall_s", context.wall_s}}}};
  if (context.shard_count > 0) {
    report["shard"] = {{"index", context.shard_index}, {"count", context.shard_count}};
  }
  return report.dump(2) + "\n";
}

std::string FramesJsonl(const ScenarioResult& result) {
  std::string text;
  for (size_t i = 0; i < result.run.frames.size(); ++i) {
    const FrameRecord& record = result.run.frames[i];
    const FrameScore& score = result.metrics.frames[i];
    json line = {{"scenario", result.name},
                 {"frame", record.frame},
                 {"time", record.time_s},
                 {"timestamp", record.timestamp_s},
                 {"delivered", record.delivered},
                 {"tracked", record.tracked},
                 {"dropped_busy", record.dropped_busy},
                 {"truth_mm", Keypoints(record.truth)}};
    if (record.tracked) {
      const TrackerOutput& output = record.output;
      line["status"] = output.status;
      line["has_pose"] = output.has_pose;
      line["estimate_mm"] = output.has_pose ? Keypoints(output.keypoints) : json(nullptr);
      if (output.has_pose && !output.pose.empty()) {
        json pose = json::object();
        for (const auto& [name, value] : output.pose) pose[name] = value;
        line["pose"] = pose;
      }
      line["scored"] = score.scored;
      line["tip_error_mm"] = score.scored ? json(score.tip_error_mm) : json(nullptr);
      line["keypoint_error_mm"] = score.scored ? json(score.keypoint_error_mm) : json(nullptr);
      line["tracker_ms"] = output.total_ms;
      line["stage_ms"] = output.stage_ms;
      line["counters"] = output.counters;
      line["latency_ms"] = record.latency_ms;
    }
    text += line.dump() + "\n";
  }
  return text;
}

}  // namespace handloop::sim

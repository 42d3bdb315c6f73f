#include "sim/report_comparison.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "sim/harness_report.h"
#include "sim/input_error.h"
#include "sim/internal/json_lines.h"
#include "sim/internal/signed_rank.h"

namespace handloop::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();  // no such value

double NumberOrNaN(const json& value) { return value.is_number() ? value.get<double>() : kMissing; }

// {"a": 1, "b": {"20": 2}} -> {"a": 1, "b.20": 2}; strings (output_hash) are skipped.
std::map<std::string, double> FlatMetrics(const json& metrics) {
  std::map<std::string, double> flat;
  for (const auto& [name, value] : metrics.items()) {
    if (value.is_object()) {
      for (const auto& [key, inner] : value.items()) flat[name + "." + key] = NumberOrNaN(inner);
    } else if (!value.is_string()) {
      flat[name] = NumberOrNaN(value);
    }
  }
  return flat;
}

struct ReportFile {
  fs::path file;
  fs::path dir;
  json report;
};

ReportFile ReadReport(const fs::path& path) {
  ReportFile read;
  read.file = fs::is_directory(path) ? path / "report.json" : path;
  read.dir = read.file.parent_path();
  if (!fs::is_regular_file(read.file)) {
    throw InputError("'" + path.string() + "': no report.json (not a report)");
  }
  try {
    read.report = json::parse(internal::ReadWholeFile(read.file));
  } catch (const json::exception& error) {
    throw InputError(read.file.string() + ": not JSON: " + error.what());
  }
  if (!read.report.is_object() || internal::Member(read.report, "tool") != "handloop" ||
      !read.report["scenarios"].is_array()) {
    throw InputError(read.file.string() + ": not a handloop report");
  }
  const json& version = read.report["schema_version"];
  if (!version.is_number_integer() || version.get<int>() != kReportSchemaVersion) {
    throw InputError(read.file.string() + ": schema_version " + version.dump() +
                     ", this handloop reads " + std::to_string(kReportSchemaVersion));
  }
  return read;
}

// tracker_ms by frame for each scenario whose frames the report directory holds.
std::map<std::string, std::map<int, double>> ReadTimings(const ReportFile& report) {
  std::map<std::string, std::map<int, double>> timings;
  const json& scenarios = internal::Member(report.report, "scenarios");
  for (const json& scenario : scenarios) {
    const std::string name = scenario.value("name", "");
    fs::path frames = report.dir / "frames" / (name + ".jsonl");
    if (!fs::is_regular_file(frames)) frames = report.dir / "frames.jsonl";
    if (!fs::is_regular_file(frames) ||
        (frames.filename() == "frames.jsonl" && scenarios.size() != 1)) {
      continue;
    }
    std::map<int, double>& by_frame = timings[name];
    internal::ForEachJsonLine(frames, [&by_frame](const json& record, const std::string& where) {
      if (!record.is_object() || !internal::Member(record, "frame").is_number_integer()) {
        throw InputError(where + ": not a frame record (no integer 'frame')");
      }
      if (internal::BooleanMember(record, "tracked", false, where) &&
          internal::Member(record, "tracker_ms").is_number()) {
        by_frame[internal::Member(record, "frame").get<int>()] =
            internal::Member(record, "tracker_ms").get<double>();
      }
    });
  }
  return timings;
}

std::string StringOr(const json& object, const char* key, const char* fallback) {
  return object.is_object() && object.contains(key) && object[key].is_string()
             ? object[key].get<std::string>()
             : fallback;
}

// How a metric is judged.
enum class Rule { kError, kPercent, kFramesLost, kNoIncrease, kReported };

struct MetricRule {
  const char* metric;
  Rule rule;
};

constexpr MetricRule kMetricRules[] = {
    {"tip_error_mm_mean", Rule::kError},
    {"tip_error_mm_median", Rule::kError},
    {"keypoint_error_mm_mean", Rule::kError},
    {"pct_frames_tip_error_below_mm.15", Rule::kPercent},
    {"pct_frames_tip_error_below_mm.20", Rule::kPercent},
    {"pct_frames_tip_error_below_mm.25", Rule::kPercent},
    {"pct_frames_tip_error_below_mm.30", Rule::kPercent},
    {"frames_lost", Rule::kFramesLost},
    {"loss_events_unrecovered", Rule::kNoIncrease},
    {"tip_error_mm_max", Rule::kReported},
    {"jitter_mm_per_frame2", Rule::kReported},
    {"recovery_frames_max", Rule::kReported},
    {"counters_per_frame_mean.gaussian_pairs", Rule::kReported},
    {"counters_per_frame_mean.evaluations", Rule::kReported},
    {"tracker_ms_p50", Rule::kReported},
    {"tracker_ms_p95", Rule::kReported},
};

double Metric(const ComparedReport::Scenario& scenario, const std::string& name) {
  const auto found = scenario.metrics.find(name);
  return found == scenario.metrics.end() ? kMissing : found->second;
}

MetricChange CompareMetric(const MetricRule& rule, const ComparedReport::Scenario& base,
                           const ComparedReport::Scenario& candidate,
                           const ComparisonTolerances& tolerances) {
  MetricChange change;
  change.metric = rule.metric;
  change.base = Metric(base, rule.metric);
  change.candidate = Metric(candidate, rule.metric);
  change.gated = rule.rule != Rule::kReported;
  if (!change.gated || std::isnan(change.base)) return change;
  double worse_by = change.candidate - change.base;  // positive = worse
  switch (rule.rule) {
    case Rule::kError:
      change.allowed = std::max(tolerances.error_mm, tolerances.error_fraction * change.base);
      break;
    case Rule::kPercent:
      change.allowed = tolerances.pct_points;
      worse_by = -worse_by;
      break;
    case Rule::kFramesLost:
      change.allowed = tolerances.frames_lost;
      break;
    case Rule::kNoIncrease:
    case Rule::kReported:
      change.allowed = 0.0;
      break;
  }
  change.regression = std::isnan(change.candidate) || worse_by > change.allowed;
  return change;
}

// Per frame, the least-disturbed (smallest) time over the runs that timed it.
std::map<int, double> FastestPerFrame(const ComparedReport& report, const std::string& name,
                                      int* runs) {
  std::map<int, double> fastest;
  *runs = 0;
  for (const auto& run : report.timing_runs) {
    const auto found = run.find(name);
    if (found == run.end() || found->second.empty()) continue;
    ++*runs;
    for (const auto& [frame, ms] : found->second) {
      const auto [slot, inserted] = fastest.emplace(frame, ms);
      if (!inserted) slot->second = std::min(slot->second, ms);
    }
  }
  return fastest;
}

double Median(std::vector<double> values) {
  if (values.empty()) return kMissing;
  const size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + middle, values.end());
  double upper = values[middle];
  if (values.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + middle));
}

LatencyChange CompareLatency(const ComparedReport& base, const ComparedReport& candidate,
                             const std::string& name, const ComparisonTolerances& tolerances) {
  LatencyChange change;
  const std::map<int, double> base_ms = FastestPerFrame(base, name, &change.base_runs);
  const std::map<int, double> candidate_ms =
      FastestPerFrame(candidate, name, &change.candidate_runs);
  if (change.base_runs == 0 || change.candidate_runs == 0) {
    change.reason = std::string("no per-frame timings in ") +
                    (change.base_runs == 0 ? "the base" : "the candidate");
    return change;
  }
  std::vector<double> differences, ratios;
  for (const auto& [frame, ms] : base_ms) {
    const auto other = candidate_ms.find(frame);
    if (other == candidate_ms.end() || !(ms > 0.0)) continue;
    differences.push_back(other->second - ms);
    ratios.push_back(other->second / ms);
  }
  change.frames = static_cast<int>(differences.size());
  const internal::SignedRankResult test = internal::WilcoxonSignedRank(differences);
  if (test.pairs < internal::kMinSignedRankPairs) {
    change.reason =
        "fewer than " + std::to_string(internal::kMinSignedRankPairs) + " frames timed differently";
    return change;
  }
  change.median_ratio = Median(ratios);
  change.p_value = test.p_two_sided;
  const bool significant = change.p_value < tolerances.latency_alpha;
  change.verdict =
      !significant                                                 ? LatencyVerdict::kUnchanged
      : change.median_ratio >= 1.0 + tolerances.latency_min_effect ? LatencyVerdict::kSlower
      : change.median_ratio <= 1.0 - tolerances.latency_min_effect ? LatencyVerdict::kFaster
                                                                   : LatencyVerdict::kUnchanged;
  const int runs = std::min(change.base_runs, change.candidate_runs);
  if (base.cpu_model != candidate.cpu_model) {
    change.reason = "measured on different machines: reported, not gating";
  } else if (runs < tolerances.min_runs_to_gate_latency) {
    change.reason = std::to_string(runs) + " run(s) on a side, " +
                    std::to_string(tolerances.min_runs_to_gate_latency) +
                    " needed to gate: reported, not gating";
  } else {
    change.gating = true;
  }
  change.regression = change.gating && change.verdict == LatencyVerdict::kSlower;
  return change;
}

}  // namespace

const char* LatencyVerdictName(LatencyVerdict verdict) {
  switch (verdict) {
    case LatencyVerdict::kNotCompared:
      return "not compared";
    case LatencyVerdict::kUnchanged:
      return "unchanged";
    case LatencyVerdict::kSlower:
      return "slower";
    case LatencyVerdict::kFaster:
      return "faster";
  }
  return "unknown";
}

ComparedReport LoadComparedReport(const fs::path& path, const std::vector<fs::path>& more_runs) {
  const ReportFile file = ReadReport(path);
  ComparedReport report;
  report.source = file.file.string();
  report.git_commit = StringOr(internal::Member(file.report, "build"), "git_commit", "unknown");
  report.mode = StringOr(file.report, "mode", "unknown");
  report.cpu_model = StringOr(internal::Member(file.report, "machine"), "cpu_model", "unknown");
  if (internal::Member(file.report, "tracker_overrides").is_array()) {
    for (const json& key : internal::Member(file.report, "tracker_overrides")) {
      if (key.is_string()) report.tracker_overrides.push_back(key.get<std::string>());
    }
  }
  for (const json& entry : internal::Member(file.report, "scenarios")) {
    if (!entry.is_object() || !internal::Member(entry, "name").is_string() ||
        !internal::Member(entry, "metrics").is_object()) {
      throw InputError(report.source + ": a scenario without a name or metrics");
    }
    ComparedReport::Scenario scenario;
    scenario.name = internal::Member(entry, "name").get<std::string>();
    scenario.passed = internal::BooleanMember(entry, "passed", false, report.source);
    scenario.as_expected = internal::BooleanMember(entry, "as_expected", false, report.source);
    scenario.metrics = FlatMetrics(internal::Member(entry, "metrics"));
    scenario.output_hash = StringOr(internal::Member(entry, "metrics"), "output_hash", "");
    report.scenarios[scenario.name] = std::move(scenario);
  }
  auto timings = ReadTimings(file);
  if (!timings.empty()) report.timing_runs.push_back(std::move(timings));
  for (const fs::path& run : more_runs) {
    const ReportFile other = ReadReport(run);
    for (const char* key : {"build", "mode", "tracker_overrides"}) {
      if (internal::Member(other.report, key) == internal::Member(file.report, key)) continue;
      throw InputError(other.file.string() + ": " + key + " " +
                       internal::Member(other.report, key).dump() + " differs from " +
                       report.source + "'s " + internal::Member(file.report, key).dump() +
                       " (repeated runs come from one build and settings)");
    }
    report.timing_runs.push_back(ReadTimings(other));
  }
  return report;
}

ReportComparison CompareReports(const ComparedReport& base, const ComparedReport& candidate,
                                const ComparisonTolerances& tolerances) {
  if (base.mode != candidate.mode) {
    throw InputError(candidate.source + ": mode '" + candidate.mode + "', but " + base.source +
                     " is '" + base.mode + "' (compare runs of the same clock mode)");
  }
  ReportComparison comparison;
  comparison.base_source = base.source;
  comparison.candidate_source = candidate.source;
  comparison.base_commit = base.git_commit;
  comparison.candidate_commit = candidate.git_commit;
  comparison.tolerances = tolerances;
  std::map<std::string, ScenarioComparison> by_name;
  for (const auto& [name, scenario] : base.scenarios) {
    ScenarioComparison& compared = by_name[name];
    compared.name = name;
    const auto other = candidate.scenarios.find(name);
    if (other == candidate.scenarios.end()) {
      compared.presence = ScenarioComparison::Presence::kOnlyBase;
      compared.regressions = 1;  // coverage lost
      continue;
    }
    compared.outputs_identical =
        !scenario.output_hash.empty() && scenario.output_hash == other->second.output_hash;
    compared.verdict_regressed = scenario.as_expected && !other->second.as_expected;
    for (const MetricRule& rule : kMetricRules) {
      compared.metrics.push_back(CompareMetric(rule, scenario, other->second, tolerances));
      compared.regressions += compared.metrics.back().regression ? 1 : 0;
    }
    compared.latency = CompareLatency(base, candidate, name, tolerances);
    compared.regressions +=
        (compared.verdict_regressed ? 1 : 0) + (compared.latency.regression ? 1 : 0);
  }
  for (const auto& [name, scenario] : candidate.scenarios) {
    if (by_name.count(name)) continue;
    ScenarioComparison& compared = by_name[name];
    compared.name = name;
    compared.presence = ScenarioComparison::Presence::kOnlyCandidate;
  }
  for (auto& [name, compared] : by_name) {
    comparison.regressions += compared.regressions;
    comparison.scenarios.push_back(std::move(compared));
  }
  return comparison;
}

}  // namespace handloop::sim

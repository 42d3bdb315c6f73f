// Comparing two harness reports (handloop compare, and handloop suite --baseline):
// per scenario and metric the change, with accuracy regressions beyond documented
// tolerances as failures, and tracker time compared frame by frame with a rank test
// over repeated runs (sim/HARNESS.md, "Comparing reports").
//
// Accuracy figures are deterministic, so one run of each side is enough for them.
// Wall-clock figures are not: latency is judged only from per-frame timings
// (frames.jsonl), paired by frame, with the Wilcoxon signed-rank test and a minimum
// effect size, and it gates only when both sides come with at least
// `min_runs_to_gate_latency` runs measured on the same machine.
#ifndef HANDLOOP_SIM_REPORT_COMPARISON_H_
#define HANDLOOP_SIM_REPORT_COMPARISON_H_

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace handloop::sim {

// One side of a comparison, read from report.json (and its frames when present).
struct ComparedReport {
  struct Scenario {
    std::string name;
    bool passed = false;
    bool as_expected = false;
    std::map<std::string, double> metrics;  // flat names as criteria use them; null = NaN
    std::string output_hash;
  };
  std::string source;  // the path it was read from, for messages
  std::string git_commit;
  std::string mode;
  std::string cpu_model;
  std::vector<std::string> tracker_overrides;
  std::map<std::string, Scenario> scenarios;  // by name
  // Per run, per scenario, tracker_ms by frame index: the report's own frames first
  // (if it has them), then every further run given.
  std::vector<std::map<std::string, std::map<int, double>>> timing_runs;
};

// Reads a report directory (report.json, frames/NAME.jsonl or frames.jsonl) or a
// report.json file (frames beside it, if any), plus further report directories of
// the same build and scenarios whose frames add timing runs. Throws InputError naming
// the file and the problem (not a report, wrong schema version, runs of another
// build or mode).
ComparedReport LoadComparedReport(const std::filesystem::path& report,
                                  const std::vector<std::filesystem::path>& more_runs = {});

struct ComparisonTolerances {
  // Error metrics (mm, lower is better) regress when candidate - base exceeds
  // max(error_mm, error_fraction * base).
  double error_mm = 0.5;
  double error_fraction = 0.05;
  // pct_frames_tip_error_below_mm.* (higher is better) regress below base - points.
  double pct_points = 2.0;
  // frames_lost regresses above base + frames_lost.
  double frames_lost = 2.0;
  // Latency: a change counts when the signed-rank p-value is below latency_alpha and
  // the median per-frame ratio differs from 1 by at least latency_min_effect.
  double latency_alpha = 0.001;
  double latency_min_effect = 0.10;
  int min_runs_to_gate_latency = 2;
};

struct MetricChange {
  std::string metric;
  double base = 0.0;
  double candidate = 0.0;
  bool gated = false;       // accuracy metric with a tolerance
  double allowed = 0.0;     // gated: the change allowed in the worse direction
  bool regression = false;  // gated and worse by more than allowed (or turned NaN)
};

enum class LatencyVerdict { kNotCompared, kUnchanged, kSlower, kFaster };
const char* LatencyVerdictName(LatencyVerdict verdict);

struct LatencyChange {
  LatencyVerdict verdict = LatencyVerdict::kNotCompared;
  std::string reason;  // why not compared, or why not gating
  int base_runs = 0;
  int candidate_runs = 0;
  int frames = 0;             // paired frames
  double median_ratio = 1.0;  // median over frames of candidate / base tracker ms
  double p_value = 1.0;
  bool gating = false;      // enough runs on the same machine
  bool regression = false;  // gating and slower
};

struct ScenarioComparison {
  enum class Presence { kBoth, kOnlyBase, kOnlyCandidate };
  std::string name;
  Presence presence = Presence::kBoth;
  bool outputs_identical = false;  // same output_hash: the tracker did exactly the same
  bool verdict_regressed = false;  // as expected in base, not in the candidate
  std::vector<MetricChange> metrics;
  LatencyChange latency;
  int regressions = 0;  // gated metrics, verdict, latency; a missing scenario counts 1
};

struct ReportComparison {
  std::string base_source, candidate_source;
  std::string base_commit, candidate_commit;
  ComparisonTolerances tolerances;
  std::vector<ScenarioComparison> scenarios;  // name order
  int regressions = 0;
};

// Throws InputError when the reports cannot be compared (different clock modes).
ReportComparison CompareReports(const ComparedReport& base, const ComparedReport& candidate,
                                const ComparisonTolerances& tolerances);

// Markdown for a CI comment: a headline, a table per scenario, the regressions.
std::string ComparisonMarkdown(const ReportComparison& comparison);
// The terminal version: one line per scenario, the regressions below it.
std::string ComparisonText(const ReportComparison& comparison);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_REPORT_COMPARISON_H_

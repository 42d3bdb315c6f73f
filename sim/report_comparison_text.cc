// The human-readable forms of a ReportComparison: markdown and terminal text.
#include <cmath>
#include <cstdio>
#include <string>

#include "sim/report_comparison.h"

namespace handloop::sim {
namespace {

std::string Number(double value, const char* format = "%.2f") {
  if (!std::isfinite(value)) return "n/a";
  char text[48];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string Signed(double value) {
  if (!std::isfinite(value)) return "n/a";
  return (value >= 0.0 ? "+" : "") + Number(value);
}

const MetricChange* Find(const ScenarioComparison& scenario, const std::string& metric) {
  for (const MetricChange& change : scenario.metrics) {
    if (change.metric == metric) return &change;
  }
  return nullptr;
}

// "12.30 -> 13.90 (+1.60)", or "12.30" when unchanged.
// strong: the markup around a regression ("**" in markdown).
std::string Change(const ScenarioComparison& scenario, const std::string& metric, const char* arrow,
                   const std::string& strong) {
  const MetricChange* change = Find(scenario, metric);
  if (change == nullptr) return "";
  const bool same = change->base == change->candidate ||
                    (std::isnan(change->base) && std::isnan(change->candidate));
  if (same) return Number(change->base);
  std::string text = Number(change->base) + " " + arrow + " " + Number(change->candidate) + " (" +
                     Signed(change->candidate - change->base) + ")";
  return change->regression ? strong + text + strong : text;
}

std::string Latency(const LatencyChange& latency, const std::string& strong) {
  if (latency.verdict == LatencyVerdict::kNotCompared) return "not compared";
  std::string text = std::string(LatencyVerdictName(latency.verdict)) + " (x" +
                     Number(latency.median_ratio) + ", p " + Number(latency.p_value, "%.2g") + ")";
  if (!latency.gating) text += ", advisory";
  return latency.regression ? strong + text + strong : text;
}

std::string Verdict(const ScenarioComparison& scenario) {
  switch (scenario.presence) {
    case ScenarioComparison::Presence::kOnlyBase:
      return "missing in the candidate";
    case ScenarioComparison::Presence::kOnlyCandidate:
      return "new";
    case ScenarioComparison::Presence::kBoth:
      break;
  }
  return scenario.regressions > 0 ? "regressed" : "ok";
}

// One line per regression of the scenario.
std::vector<std::string> RegressionLines(const ScenarioComparison& scenario, const char* arrow) {
  std::vector<std::string> lines;
  if (scenario.presence == ScenarioComparison::Presence::kOnlyBase) {
    lines.push_back(scenario.name + ": in the base, missing in the candidate");
  }
  if (scenario.verdict_regressed) {
    lines.push_back(scenario.name + ": verdict as expected in the base, not in the candidate");
  }
  for (const MetricChange& change : scenario.metrics) {
    if (!change.regression) continue;
    const bool higher_is_better = change.metric.rfind("pct_frames", 0) == 0;
    lines.push_back(scenario.name + ": " + change.metric + " " + Number(change.base) + " " + arrow +
                    " " + Number(change.candidate) + " (" + Signed(change.candidate - change.base) +
                    ", allowed " + (higher_is_better ? "-" : "+") + Number(change.allowed) + ")");
  }
  if (scenario.latency.regression) {
    lines.push_back(scenario.name + ": tracker time per frame x" +
                    Number(scenario.latency.median_ratio) + " (signed-rank p " +
                    Number(scenario.latency.p_value, "%.2g") + " over " +
                    std::to_string(scenario.latency.frames) + " frames, " +
                    std::to_string(scenario.latency.base_runs) + " and " +
                    std::to_string(scenario.latency.candidate_runs) + " runs)");
  }
  return lines;
}

std::string Headline(const ReportComparison& comparison) {
  const std::string count = std::to_string(comparison.scenarios.size()) + " scenario" +
                            (comparison.scenarios.size() == 1 ? "" : "s");
  if (comparison.regressions == 0) return "no regressions in " + count;
  return std::to_string(comparison.regressions) + " regression" +
         (comparison.regressions == 1 ? "" : "s") + " in " + count;
}

std::string Tolerances(const ComparisonTolerances& tolerances) {
  return "error means and medians may grow by max(" + Number(tolerances.error_mm) + " mm, " +
         Number(100.0 * tolerances.error_fraction, "%.0f") + "%), % frames below a bound fall by " +
         Number(tolerances.pct_points, "%.1f") + " points, frames lost grow by " +
         Number(tolerances.frames_lost, "%.0f") +
         "; tracker time: Wilcoxon signed-rank over frames, p < " +
         Number(tolerances.latency_alpha, "%.3g") + " and a median change of at least " +
         Number(100.0 * tolerances.latency_min_effect, "%.0f") + "%, gating with " +
         std::to_string(tolerances.min_runs_to_gate_latency) + "+ runs per side on one machine";
}

}  // namespace

std::string ComparisonMarkdown(const ReportComparison& comparison) {
  std::string text = "## handloop compare: " + Headline(comparison) + "\n\n";
  text += "Base `" + comparison.base_commit.substr(0, 12) + "` (`" + comparison.base_source +
          "`), candidate `" + comparison.candidate_commit.substr(0, 12) + "` (`" +
          comparison.candidate_source + "`).\n\nTolerances: " + Tolerances(comparison.tolerances) +
          ".\n\n";
  text +=
      "| scenario | tip error mean (mm) | % frames < 20 mm | frames lost | tracker ms p50 | "
      "tracker time | outputs | verdict |\n|---|---|---|---|---|---|---|---|\n";
  for (const ScenarioComparison& scenario : comparison.scenarios) {
    const bool both = scenario.presence == ScenarioComparison::Presence::kBoth;
    const std::string verdict = Verdict(scenario);
    text += "| " + scenario.name + " | " + Change(scenario, "tip_error_mm_mean", "&rarr;", "**") +
            " | " + Change(scenario, "pct_frames_tip_error_below_mm.20", "&rarr;", "**") + " | " +
            Change(scenario, "frames_lost", "&rarr;", "**") + " | " +
            Change(scenario, "tracker_ms_p50", "&rarr;", "**") + " | " +
            (both ? Latency(scenario.latency, "**") : "") + " | " +
            (both ? (scenario.outputs_identical ? "identical" : "differ") : "") + " | " +
            (verdict == "regressed" ? "**regressed**" : verdict) + " |\n";
  }
  std::string regressions;
  for (const ScenarioComparison& scenario : comparison.scenarios) {
    for (const std::string& line : RegressionLines(scenario, "&rarr;")) {
      regressions += "- " + line + "\n";
    }
  }
  if (!regressions.empty()) text += "\n### Regressions\n\n" + regressions;
  return text;
}

std::string ComparisonText(const ReportComparison& comparison) {
  std::string text;
  for (const ScenarioComparison& scenario : comparison.scenarios) {
    char line[512];
    std::snprintf(line, sizeof line, "%-28s %-10s tip mean %s mm, %% < 20 mm %s, time %s\n",
                  scenario.name.c_str(), Verdict(scenario).c_str(),
                  Change(scenario, "tip_error_mm_mean", "->", "").c_str(),
                  Change(scenario, "pct_frames_tip_error_below_mm.20", "->", "").c_str(),
                  scenario.presence == ScenarioComparison::Presence::kBoth
                      ? Latency(scenario.latency, "").c_str()
                      : "");
    text += line;
    for (const std::string& regression : RegressionLines(scenario, "->")) {
      text += "    regression: " + regression + "\n";
    }
  }
  text += "compare: " + Headline(comparison) + "\n";
  return text;
}

}  // namespace handloop::sim

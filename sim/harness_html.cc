#include "sim/harness_html.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>

#include "sim/input_error.h"
#include "sim/internal/html_plots.h"
#include "sim/internal/html_snapshots.h"
#include "sim/internal/html_text.h"
#include "sim/internal/number_text.h"

namespace handloop::sim {
namespace {

using internal::EscapeHtml;
using internal::Fixed;

constexpr const char* kStyle = R"css(
body{font:14px/1.4 system-ui,sans-serif;margin:1.5em auto;max-width:1340px;color:#222;padding:0 1em}
h1{font-size:1.5em;margin:0 0 .3em}h2{font-size:1.25em;margin:0 0 .4em}
h3{font-size:1.05em;margin:1em 0 .3em}
table{border-collapse:collapse;margin:.4em 0}td,th{border:1px solid #ccc;padding:2px 7px}
th{background:#f0f0f0;text-align:left}td.n{text-align:right;font-variant-numeric:tabular-nums}
.banner{padding:.5em 1em;border-radius:4px;font-weight:bold;margin:.6em 0}
.verdict{padding:1px 8px;border-radius:3px;font-weight:bold;white-space:nowrap}
.banner.pass,.verdict.pass{background:#d6f5d6;color:#135e13}
.banner.fail,.verdict.fail{background:#f9d0d0;color:#8a1010}
.verdict.xfail{background:#e0e6fa;color:#1f3a8a}
tr.failed td{background:#fdecec}tr.optfailed td{background:#fdf6e3}
ul.failed{margin:0;padding-left:1.1em}ul.failed li.opt{color:#8a6d10}
section{border-top:2px solid #ddd;margin-top:1.6em;padding-top:.8em}
.meta{color:#555}.meta b{color:#222}code{font-size:.92em}
.plots{display:flex;flex-wrap:wrap;gap:10px}.plots figure{margin:0}
figure figcaption{font-size:.9em;color:#444}
.snaps{display:flex;flex-wrap:wrap;gap:12px}.snaps figure{margin:0}
.snaps img{width:480px;image-rendering:pixelated;border:1px solid #999}
svg.plot{background:#fff;border:1px solid #ddd}
.warn{color:#a00;font-weight:bold}
)css";

double Get(const ScenarioMetrics& metrics, const std::string& name) {
  const auto found = metrics.values.find(name);
  return found == metrics.values.end() ? std::nan("") : found->second;
}

// The section anchor: position and the name's safe characters (names may be anything).
std::string Anchor(size_t index, const std::string& name) {
  std::string id = "s" + std::to_string(index + 1) + "-";
  for (const char c : name) {
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '_' || c == '-';
    id += safe ? c : '_';
  }
  return id;
}

struct Verdict {
  std::string text;
  std::string css_class;
};
Verdict VerdictOf(const ScenarioResult& result) {
  if (result.as_expected) {
    return result.passed ? Verdict{"passed", "pass"} : Verdict{"failed, as expected", "xfail"};
  }
  return result.passed ? Verdict{"PASSED, expected fail", "fail"} : Verdict{"FAILED", "fail"};
}

std::string BoundText(const CriterionResult& criterion) {
  using internal::FormatNumber;
  if (criterion.min && criterion.max) {
    return "in [" + FormatNumber(*criterion.min) + ", " + FormatNumber(*criterion.max) + "]";
  }
  if (criterion.min) return "\u2265 " + FormatNumber(*criterion.min);
  if (criterion.max) return "\u2264 " + FormatNumber(*criterion.max);
  return "any number";
}

std::string CriterionClass(const CriterionResult& criterion) {
  return criterion.passed ? "pass" : criterion.optional ? "opt" : "fail";
}

std::string MetricCell(const ScenarioMetrics& metrics, const std::string& name, int decimals) {
  return "<td class=\"n\">" + Fixed(Get(metrics, name), decimals) + "</td>";
}

std::string ShortHash(const std::string& hash) {
  const size_t colon = hash.find(':');
  const std::string digits = colon == std::string::npos ? hash : hash.substr(colon + 1);
  return digits.substr(0, 8);
}

double ItemFps(const HtmlScenario& item) {
  if (item.scenario != nullptr) return item.scenario->fps;
  if (item.recording != nullptr && item.recording->fps > 0.0) return item.recording->fps;
  return 60.0;
}

std::string Header(const std::vector<HtmlScenario>& scenarios, const ReportContext& context) {
  const BuildInfo build = CurrentBuildInfo();
  const MachineInfo machine = CurrentMachine();
  std::string overrides;
  for (const std::string& item : context.tracker_overrides) overrides += " " + item;
  std::string html = "<h1>handloop " + EscapeHtml(context.command) + " report</h1>";
  html += "<p class=\"meta\"><b>mode</b> " + std::string(ClockModeName(context.clock)) +
          " &middot; <b>threads</b> " + std::to_string(context.threads) +
          " &middot; <b>tracker overrides</b> " +
          (overrides.empty() ? "none" : "<code>" + EscapeHtml(overrides.substr(1)) + "</code>") +
          " &middot; <b>wall</b> " + Fixed(context.wall_s, 1) + " s<br><b>build</b> <code>" +
          EscapeHtml(build.git_commit.substr(0, 12)) + "</code> " + EscapeHtml(build.compiler) +
          " " + EscapeHtml(build.build_type) + " &middot; <b>machine</b> " +
          std::to_string(machine.cores) + " threads, " + EscapeHtml(machine.cpu_model) + "</p>";
  std::string unexpected;
  int passed = 0;
  for (const HtmlScenario& scenario : scenarios) {
    passed += scenario.result->passed ? 1 : 0;
    if (!scenario.result->as_expected) unexpected += ", " + EscapeHtml(scenario.result->name);
  }
  const std::string counts = std::to_string(scenarios.size()) + " scenario" +
                             (scenarios.size() == 1 ? "" : "s") + ", " + std::to_string(passed) +
                             " passed";
  html += unexpected.empty()
              ? "<div class=\"banner pass\">All as expected: " + counts + "</div>"
              : "<div class=\"banner fail\">NOT as expected: " + unexpected.substr(2) + " (" +
                    counts + ")</div>";
  return html;
}

std::string SummaryTable(const std::vector<HtmlScenario>& scenarios) {
  std::string html =
      "<table><tr><th>scenario</th><th>verdict</th><th>tip error mean</th><th>median</th>"
      "<th>max (mm)</th><th>&lt;15</th><th>&lt;20</th><th>&lt;25</th><th>&lt;30 mm (%)</th>"
      "<th>frames lost</th><th>tracker ms p50</th><th>p95</th><th>hash</th>"
      "<th>failed criteria</th></tr>";
  for (size_t i = 0; i < scenarios.size(); ++i) {
    const ScenarioResult& result = *scenarios[i].result;
    const ScenarioMetrics& metrics = result.metrics;
    const std::string anchor = Anchor(i, result.name);
    const Verdict verdict = VerdictOf(result);
    html += "<tr><td><a href=\"#" + anchor + "\">" + EscapeHtml(result.name) +
            "</a></td><td><span class=\"verdict " + verdict.css_class + "\">" + verdict.text +
            "</span></td>";
    html += MetricCell(metrics, "tip_error_mm_mean", 1) +
            MetricCell(metrics, "tip_error_mm_median", 1) +
            MetricCell(metrics, "tip_error_mm_max", 1);
    for (const char* bound : {"15", "20", "25", "30"}) {
      html += MetricCell(metrics, std::string("pct_frames_tip_error_below_mm.") + bound, 1);
    }
    html += MetricCell(metrics, "frames_lost", 0) + MetricCell(metrics, "tracker_ms_p50", 2) +
            MetricCell(metrics, "tracker_ms_p95", 2) + "<td><code title=\"" +
            EscapeHtml(metrics.output_hash) + "\">" + EscapeHtml(ShortHash(metrics.output_hash)) +
            "</code></td><td>";
    std::string failed;
    for (const CriterionResult& criterion : result.criteria) {
      if (criterion.passed) continue;
      failed += std::string("<li") + (criterion.optional ? " class=\"opt\"" : "") + "><a href=\"#" +
                anchor + "-criteria\">" + EscapeHtml(criterion.metric) + " = " +
                Fixed(criterion.value, 2) + ", needs " + EscapeHtml(BoundText(criterion)) + "</a>" +
                (criterion.optional ? " (optional)" : "") + "</li>";
    }
    html += failed.empty() ? "none" : "<ul class=\"failed\">" + failed + "</ul>";
    html += "</td></tr>";
  }
  return html + "</table>";
}

std::string CriteriaTable(const ScenarioResult& result, const std::string& anchor) {
  if (result.criteria.empty()) return "<p id=\"" + anchor + "-criteria\">No criteria.</p>";
  std::string html = "<table id=\"" + anchor +
                     "-criteria\"><tr><th>criterion</th><th>bound</th><th>value</th>"
                     "<th>result</th><th>where</th></tr>";
  for (const CriterionResult& criterion : result.criteria) {
    const std::string row = criterion.passed     ? ""
                            : criterion.optional ? " class=\"optfailed\""
                                                 : " class=\"failed\"";
    const std::string outcome = criterion.passed     ? "passed"
                                : criterion.optional ? "failed (optional)"
                                                     : "<b>FAILED</b>";
    html += "<tr" + row + "><td><code>" + EscapeHtml(criterion.metric) + "</code></td><td>" +
            EscapeHtml(BoundText(criterion)) + "</td><td class=\"n\">" + Fixed(criterion.value, 2) +
            "</td><td>" + outcome + "</td><td>" + EscapeHtml(criterion.where.Text()) + "</td></tr>";
  }
  return html + "</table>";
}

std::string ErrorPlot(const HtmlScenario& item, const std::vector<int>& worst,
                      const std::string& anchor) {
  const ScenarioResult& result = *item.result;
  internal::ErrorSeries series;
  series.fps = ItemFps(item);
  for (size_t i = 0; i < result.run.frames.size(); ++i) {
    const FrameRecord& record = result.run.frames[i];
    const FrameScore score =
        i < result.metrics.frames.size() ? result.metrics.frames[i] : FrameScore{};
    series.tip_mm.push_back(score.scored ? std::optional(score.tip_error_mm) : std::nullopt);
    series.keypoint_mm.push_back(score.scored ? std::optional(score.keypoint_error_mm)
                                              : std::nullopt);
    series.lost.push_back(record.tracked && record.output.status == kStatusLost);
    series.untracked.push_back(!record.tracked);
  }
  for (const CriterionResult& criterion : result.criteria) {
    const bool tip = criterion.metric.rfind("tip_error_mm_", 0) == 0;
    if (!tip && criterion.metric.rfind("keypoint_error_mm_", 0) != 0) continue;
    const std::string name = criterion.metric;
    if (criterion.max) {
      series.bounds.push_back({*criterion.max,
                               name + " \u2264 " + internal::FormatNumber(*criterion.max),
                               CriterionClass(criterion)});
    }
    if (criterion.min) {
      series.bounds.push_back({*criterion.min,
                               name + " \u2265 " + internal::FormatNumber(*criterion.min),
                               CriterionClass(criterion)});
    }
  }
  const double mean = Get(result.metrics, "tip_error_mm_mean");
  series.bounds.push_back({mean, "mean " + Fixed(mean, 1) + " mm", "ref"});
  series.marked_frames = worst;
  series.snapshot_anchor = anchor + "-worst";
  return "<figure>" + internal::ErrorOverTimeSvg(series) +
         "<figcaption>Per-frame error (mm) over the scenario's frames: fingertip (dark) and "
         "21-keypoint (light) error, lost frames shaded, frames not tracked ticked at the "
         "bottom, criteria bounds dashed (green passed, red failed, amber optional), #1-#3 the "
         "snapshots below.</figcaption></figure>";
}

std::string CdfPlot(const ScenarioResult& result) {
  std::vector<double> errors;
  for (const FrameScore& score : result.metrics.frames) {
    if (score.scored) errors.push_back(score.tip_error_mm);
  }
  std::vector<internal::CdfRequirement> required;
  const std::string prefix = "pct_frames_tip_error_below_mm.";
  for (const CriterionResult& criterion : result.criteria) {
    if (criterion.metric.rfind(prefix, 0) != 0 || !criterion.min) continue;
    const double bound = std::atof(criterion.metric.substr(prefix.size()).c_str());
    required.push_back({bound, *criterion.min, CriterionClass(criterion)});
  }
  return "<figure>" + internal::ErrorCdfSvg(errors, required) +
         "<figcaption>Cumulative fingertip error: % of scored frames below each error, marked "
         "at 15/20/25/30 mm; criteria minima as bars.</figcaption></figure>";
}

std::string TimePlot(const ScenarioResult& result) {
  std::vector<double> times;
  for (const FrameRecord& record : result.run.frames) {
    if (record.tracked) times.push_back(record.output.total_ms);
  }
  std::vector<internal::PlotLine> lines;
  const double p50 = Get(result.metrics, "tracker_ms_p50");
  const double p95 = Get(result.metrics, "tracker_ms_p95");
  lines.push_back({p50, "p50 " + Fixed(p50, 2), "ref"});
  lines.push_back({p95, "p95 " + Fixed(p95, 2), "ref"});
  for (const CriterionResult& criterion : result.criteria) {
    if (criterion.metric.rfind("tracker_ms_", 0) != 0 || !criterion.max) continue;
    lines.push_back({*criterion.max,
                     criterion.metric + " \u2264 " + internal::FormatNumber(*criterion.max),
                     CriterionClass(criterion)});
  }
  return "<figure>" +
         internal::HistogramSvg(times, "tracker time per frame (ms, wall clock)", lines) +
         "<figcaption>Tracker time per tracked frame (wall clock; latency p50 " +
         Fixed(Get(result.metrics, "latency_ms_p50"), 2) + " ms, p95 " +
         Fixed(Get(result.metrics, "latency_ms_p95"), 2) + " ms).</figcaption></figure>";
}

std::string Snapshots(const HtmlScenario& item, const std::vector<int>& worst,
                      const std::string& anchor, int threads) {
  std::vector<internal::Snapshot> snapshots;
  if (item.recording != nullptr) {
    snapshots = internal::MakeRecordedSnapshots(
        *item.recording, *item.result,
        worst.empty() ? internal::SpreadFrames(item.result->run, kHtmlSnapshots) : worst);
  } else if (item.scenario == nullptr || item.rig == nullptr) {
    return "<p>No snapshots: the scenario and its hand were not given to the report.</p>";
  } else if (worst.empty()) {
    return "<p>No snapshots: no frame was scored.</p>";
  } else {
    snapshots = internal::MakeSnapshots(*item.scenario, *item.rig, *item.result, worst, threads);
  }
  if (snapshots.empty()) return "<p>No snapshots: no frame was tracked.</p>";
  std::string html = "<div class=\"snaps\">";
  for (size_t rank = 0; rank < snapshots.size(); ++rank) {
    const internal::Snapshot& snapshot = snapshots[rank];
    html += "<figure id=\"" + anchor + "-worst-" + std::to_string(rank + 1) +
            "\"><img alt=\"frame " + std::to_string(snapshot.frame) +
            "\" src=\"data:image/png;base64," + internal::Base64(snapshot.png) +
            "\"><figcaption><b>#" + std::to_string(rank + 1) + "</b> frame " +
            std::to_string(snapshot.frame) + ", t = " + Fixed(snapshot.time_s, 3) +
            (std::isfinite(snapshot.tip_error_mm)
                 ? " s, fingertip error <b>" + Fixed(snapshot.tip_error_mm, 1) + " mm</b>"
                 : std::string(" s (not annotated)")) +
            ", status " + EscapeHtml(snapshot.status) +
            (snapshot.pose_held ? " (no pose: scored with the last one)" : "") +
            (snapshot.truth_matches ? ""
                                    : " <span class=\"warn\">re-simulated truth differs from the "
                                      "run's</span>") +
            "</figcaption></figure>";
  }
  return html +
         "</div><p class=\"meta\">Sensor depth as the tracker saw it (turbo: red near, blue "
         "far, black no measurement); ground truth green, tracker red.</p>";
}

std::string Section(const HtmlScenario& item, size_t index, int threads) {
  const ScenarioResult& result = *item.result;
  const ScenarioMetrics& metrics = result.metrics;
  const std::string anchor = Anchor(index, result.name);
  const Verdict verdict = VerdictOf(result);
  // Distinct moments: at least 1/6 s apart.
  const double fps = ItemFps(item);
  const std::vector<int> worst = internal::WorstFrames(
      metrics, kHtmlSnapshots, std::max(1, static_cast<int>(std::lround(fps / 6.0))));
  std::string html = "<section id=\"" + anchor + "\"><h2>" + EscapeHtml(result.name) +
                     " <span class=\"verdict " + verdict.css_class + "\">" + verdict.text +
                     "</span></h2><p class=\"meta\">";
  if (item.scenario != nullptr && !item.scenario->description.empty()) {
    html += EscapeHtml(item.scenario->description) + "<br>";
  }
  html += "<b>file</b> " + EscapeHtml(result.file) + " &middot; <b>expect</b> " +
          (result.expect_pass ? "pass" : "fail") + " &middot; <b>mode</b> " +
          ClockModeName(result.clock) + " &middot; <b>tracker</b> " +
          EscapeHtml(result.run.tracker_description) + "<br><b>frames</b> " +
          std::to_string(result.run.frames.size()) + ", tracked " +
          Fixed(Get(metrics, "frames_tracked"), 0) + ", scored " +
          Fixed(Get(metrics, "frames_scored"), 0) + ", lost " +
          Fixed(Get(metrics, "frames_lost"), 0) + " in " + Fixed(Get(metrics, "loss_events"), 0) +
          " events (recovery max " + Fixed(Get(metrics, "recovery_frames_max"), 0) +
          " frames), dropped by the sensor " + Fixed(Get(metrics, "frames_dropped_sensor"), 0) +
          ", busy " + Fixed(Get(metrics, "frames_dropped_busy"), 0) +
          " &middot; <b>tip error</b> mean " + Fixed(Get(metrics, "tip_error_mm_mean"), 1) +
          ", median " + Fixed(Get(metrics, "tip_error_mm_median"), 1) + ", max " +
          Fixed(Get(metrics, "tip_error_mm_max"), 1) + " mm &middot; <b>jitter</b> " +
          Fixed(Get(metrics, "jitter_mm_per_frame2"), 2) +
          " mm/frame&sup2; &middot; <b>tip speed p95</b> " +
          Fixed(Get(metrics, "tip_speed_m_per_s_p95"), 2) + " m/s<br><b>output hash</b> <code>" +
          EscapeHtml(metrics.output_hash) + "</code> &middot; <b>wall</b> " +
          Fixed(result.run.wall_s, 2) + " s</p>";
  html += "<h3>Criteria</h3>" + CriteriaTable(result, anchor);
  html += "<h3>Error and time</h3><div class=\"plots\">" + ErrorPlot(item, worst, anchor) +
          CdfPlot(result) + TimePlot(result) + "</div>";
  html += "<h3>Worst frames by fingertip error</h3>" + Snapshots(item, worst, anchor, threads);
  return html + "</section>";
}

}  // namespace

std::string HtmlReport(const std::vector<HtmlScenario>& scenarios, const ReportContext& context) {
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>handloop " +
      EscapeHtml(context.command) + " report</title><style>" + kStyle + "</style></head><body>\n";
  html += Header(scenarios, context) + "\n" + SummaryTable(scenarios) + "\n";
  for (size_t i = 0; i < scenarios.size(); ++i) {
    html += Section(scenarios[i], i, std::max(1, context.threads)) + "\n";
  }
  return html + "</body></html>\n";
}

void WriteHtmlReport(const std::vector<HtmlScenario>& scenarios, const ReportContext& context,
                     const std::filesystem::path& dir) {
  const std::string html = HtmlReport(scenarios, context);
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  const std::filesystem::path target = dir / "index.html";
  const std::filesystem::path temporary = dir / ".index.html.partial";
  std::ofstream out(temporary, std::ios::binary);
  out << html;
  out.close();
  if (!out) throw InputError("cannot write " + temporary.string());
  std::filesystem::rename(temporary, target, error);
  if (error) throw InputError("cannot write " + target.string() + ": " + error.message());
}

}  // namespace handloop::sim

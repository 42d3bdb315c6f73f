// handloop run: one scenario through the closed loop with the real tracker, scored
// against its criteria; writes report.json, frames.jsonl and index.html (sim/HARNESS.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>

#include "sim/harness_evaluation.h"
#include "sim/harness_html.h"
#include "sim/harness_report.h"
#include "sim/input_error.h"
#include "sim/report_comparison.h"
#include "sim/scenario_rig.h"
#include "tools/adapter/tracker_adapter.h"
#include "tools/cli/commands.h"
#include "tools/cli/staged_directory.h"

namespace handloop::cli {
namespace {

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw sim::InputError("cannot write " + path.string());
}

// One line per failed criterion, then the verdict.
void PrintSummary(const sim::ScenarioResult& result, const std::string& report) {
  for (const sim::CriterionResult& criterion : result.criteria) {
    if (criterion.passed) continue;
    std::cout << "  " << (criterion.optional ? "optional criterion" : "criterion") << " "
              << criterion.metric << (criterion.min ? " >= " + std::to_string(*criterion.min) : "")
              << (criterion.max ? " <= " + std::to_string(*criterion.max) : "") << " failed: value "
              << MetricFigure(result.metrics, criterion.metric) << " (" << criterion.where.Text()
              << ")\n";
  }
  std::cout << "scenario " << result.name << ": " << (result.passed ? "passed" : "failed")
            << " (expected " << (result.expect_pass ? "pass" : "fail") << ": "
            << (result.as_expected ? "as expected" : "NOT as expected") << "); "
            << result.run.frames.size() << " frames, tip error mean "
            << MetricFigure(result.metrics, "tip_error_mm_mean") << " mm, "
            << MetricFigure(result.metrics, "pct_frames_tip_error_below_mm.20")
            << "% < 20 mm, tracker p95 " << MetricFigure(result.metrics, "tracker_ms_p95")
            << " ms; report in " << report << "\n";
}

}  // namespace

Command AddRunCommand(CLI::App& parent) {
  struct Options {
    std::string scenario;
    std::string report;
    std::vector<std::string> tracker;
    bool realtime = false;
    int threads = 1;
    bool overwrite = false;
    std::string baseline;
    sim::ComparisonTolerances tolerances;
  };
  auto options = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "run",
      "Run one scenario through the closed loop (simulated camera -> tracker -> evaluator) "
      "and write DIR/report.json, DIR/frames.jsonl and DIR/index.html. Exit 0 if the verdict "
      "is as the scenario expects, 1 if not, 2 for bad input");
  app->add_option("scenario", options->scenario, "Scenario file (YAML, scenarios/README.md)")
      ->required();
  app->add_option("--report", options->report, "Output directory")->required();
  app->add_option("--tracker", options->tracker,
                  "Tracker setting KEY=VALUE, after the scenario's own (repeatable)")
      ->allow_extra_args(false);  // one pair per --tracker: the scenario stays positional
  app->add_flag("--realtime", options->realtime,
                "Run the sensor on the wall clock at the scenario's fps: frames that arrive "
                "while the tracker is busy are dropped; criteria become optional");
  app->add_option("--threads", options->threads, "Renderer, sensor and tracker threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app->add_flag("--overwrite", options->overwrite, "Replace an existing report directory");
  app->add_option("--baseline", options->baseline,
                  "Compare the scenario with its entry in this report (a suite baseline; "
                  "DIR/compare.md); accuracy regressions make the exit code 1");
  AddComparisonToleranceOptions(app, &options->tolerances);
  AddTrackerKeysFooter(app);
  return {app, [options] {
            const auto start = std::chrono::steady_clock::now();
            const sim::Scenario scenario = sim::LoadScenario(options->scenario);
            std::optional<sim::ComparedReport> baseline;
            if (!options->baseline.empty()) {
              baseline = sim::LoadComparedReport(options->baseline);
              // Only this scenario: the rest of the suite is not missing from a run.
              for (auto it = baseline->scenarios.begin(); it != baseline->scenarios.end();) {
                it = it->first == scenario.name ? std::next(it) : baseline->scenarios.erase(it);
              }
            }
            sim::HarnessOptions harness;
            harness.clock =
                options->realtime ? sim::ClockMode::kRealtime : sim::ClockMode::kDeterministic;
            harness.threads = options->threads;
            harness.tracker_overrides = options->tracker;
            StagedDirectory output(options->report, options->overwrite);
            const sim::TrackerFactory factory = adapter::RealTrackerFactory();
            {
              // Bad input (tracker keys, criteria) is refused before the hand is built.
              const auto tracker = sim::MakeScenarioTracker(scenario, factory, harness);
              sim::CheckCriteria(scenario, tracker->StageNames(), tracker->CounterNames());
            }
            // Kept for index.html, which re-simulates its snapshot frames.
            const sim::HandRig rig = sim::BuildScenarioRig(scenario.hand);
            const sim::ScenarioResult result =
                sim::EvaluateScenario(scenario, &rig, factory, harness);
            sim::ReportContext context;
            context.command = "run";
            context.clock = harness.clock;
            context.threads = harness.threads;
            context.tracker_overrides = harness.tracker_overrides;
            context.wall_s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            WriteText(output.path() / "report.json", sim::ReportJson({result}, context));
            WriteText(output.path() / "frames.jsonl", sim::FramesJsonl(result));
            sim::WriteHtmlReport({{&result, &scenario, &rig}}, context, output.path());
            std::optional<sim::ReportComparison> comparison;
            if (baseline) {
              comparison = sim::CompareReports(*baseline, sim::LoadComparedReport(output.path()),
                                               options->tolerances);
              comparison->candidate_source =
                  (std::filesystem::path(options->report) / "report.json").string();
              WriteText(output.path() / "compare.md", sim::ComparisonMarkdown(*comparison));
            }
            output.Commit();
            PrintSummary(result, options->report);
            if (comparison) {
              if (baseline->scenarios.empty()) {
                std::cout << "scenario " << scenario.name << " is not in the baseline "
                          << options->baseline << ": nothing to compare\n";
              } else {
                std::cout << "against the baseline " << options->baseline << ":\n"
                          << sim::ComparisonText(*comparison);
              }
            }
            const bool regressed = comparison && comparison->regressions > 0;
            return result.as_expected && !regressed ? kExitOk : kExitCheckFailed;
          }};
}

std::string MetricFigure(const sim::ScenarioMetrics& metrics, const std::string& name,
                         const char* format) {
  const auto found = metrics.values.find(name);
  if (found == metrics.values.end() || !std::isfinite(found->second)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, format, found->second);
  return text;
}

}  // namespace handloop::cli

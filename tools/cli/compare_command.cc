// handloop compare: a candidate report against a base report, per scenario and metric
// (sim/report_comparison.h; sim/HARNESS.md, "Comparing reports").
#include <iostream>

#include "sim/input_error.h"
#include "sim/report_comparison.h"
#include "tools/cli/commands.h"
#include "tools/cli/text_files.h"

namespace handloop::cli {

void AddComparisonToleranceOptions(CLI::App* app, sim::ComparisonTolerances* tolerances) {
  app->add_option("--tolerance-mm", tolerances->error_mm,
                  "Error means and medians may grow by max(this, --tolerance-fraction x base)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app->add_option("--tolerance-fraction", tolerances->error_fraction,
                  "Relative part of the error tolerance")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  app->add_option("--tolerance-pct-points", tolerances->pct_points,
                  "% frames below 15/20/25/30 mm may fall by this many points")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  app->add_option("--tolerance-frames-lost", tolerances->frames_lost,
                  "Frames lost may grow by this many")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app->add_option("--latency-alpha", tolerances->latency_alpha,
                  "Significance level of the signed-rank test on tracker time per frame")
      ->capture_default_str()
      ->check(CLI::Range(1e-12, 0.5));
  app->add_option("--latency-min-effect", tolerances->latency_min_effect,
                  "Smallest median change of tracker time that counts (0.1 = 10%)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
}

Command AddCompareCommand(CLI::App& parent) {
  struct Options {
    std::string base;
    std::string candidate;
    std::vector<std::string> base_runs;
    std::vector<std::string> candidate_runs;
    std::string markdown;
    sim::ComparisonTolerances tolerances;
  };
  auto options = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "compare",
      "Compare a candidate report with a base report (report directories or report.json "
      "files): per scenario and metric the change. Accuracy regressions beyond the tolerances "
      "fail; tracker time is compared frame by frame with a signed-rank test and gates only "
      "with repeated runs of both sides on one machine (--base-run, --candidate-run). Exit 0 "
      "without regressions, 1 with, 2 for bad input");
  app->add_option("base", options->base, "The base report")->required();
  app->add_option("candidate", options->candidate, "The report to judge")->required();
  app->add_option("--base-run", options->base_runs,
                  "Another run of the base build (report directory), for tracker time "
                  "(repeatable)");
  app->add_option("--candidate-run", options->candidate_runs,
                  "Another run of the candidate build (report directory), for tracker time "
                  "(repeatable)");
  app->add_option("--markdown", options->markdown, "Also write the comparison as markdown here");
  AddComparisonToleranceOptions(app, &options->tolerances);
  return {app, [options] {
            const auto paths = [](const std::vector<std::string>& texts) {
              return std::vector<std::filesystem::path>(texts.begin(), texts.end());
            };
            const sim::ComparedReport base =
                sim::LoadComparedReport(options->base, paths(options->base_runs));
            const sim::ComparedReport candidate =
                sim::LoadComparedReport(options->candidate, paths(options->candidate_runs));
            const sim::ReportComparison comparison =
                sim::CompareReports(base, candidate, options->tolerances);
            if (!options->markdown.empty()) {
              WriteTextFileAtomically(options->markdown, sim::ComparisonMarkdown(comparison));
            }
            std::cout << sim::ComparisonText(comparison);
            return comparison.regressions == 0 ? kExitOk : kExitCheckFailed;
          }};
}

}  // namespace handloop::cli

// handloop suite: many scenarios through the closed loop (sim/HARNESS.md, "Suites"):
// every scenario is checked before any runs, they run on --threads workers, and the
// results, ordered by scenario name, go to DIR/report.json, DIR/index.html,
// DIR/frames/NAME.jsonl and, with --junit, a JUnit XML file.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>

#include "sim/harness_evaluation.h"
#include "sim/harness_html.h"
#include "sim/harness_junit.h"
#include "sim/harness_report.h"
#include "sim/input_error.h"
#include "sim/report_comparison.h"
#include "sim/scenario_rig.h"
#include "tools/adapter/tracker_adapter.h"
#include "tools/cli/commands.h"
#include "tools/cli/parallel_runs.h"
#include "tools/cli/staged_directory.h"
#include "tools/cli/text_files.h"

namespace handloop::cli {
namespace {

namespace fs = std::filesystem;

struct Shard {
  int index = 0;  // 1-based; 0 = not sharded
  int count = 0;
};

Shard ParseShard(const std::string& text) {
  Shard shard;
  if (text.empty()) return shard;
  const size_t slash = text.find('/');
  try {
    size_t used = 0;
    if (slash == std::string::npos) throw std::invalid_argument(text);
    shard.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument(text);
    shard.count = std::stoi(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    throw sim::InputError("--shard " + text + ": not K/N (e.g. 1/4)");
  }
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    throw sim::InputError("--shard " + text + ": needs 1 <= K <= N");
  }
  return shard;
}

// PATHs to scenario files: files as given, directories' *.yaml (not recursive).
std::vector<fs::path> ScenarioFiles(const std::vector<std::string>& paths) {
  std::vector<fs::path> files;
  for (const std::string& path : paths) {
    std::error_code error;
    if (fs::is_directory(path, error)) {
      std::vector<fs::path> found;
      for (const fs::directory_entry& entry : fs::directory_iterator(path, error)) {
        if (entry.path().extension() == ".yaml" && entry.is_regular_file(error)) {
          found.push_back(entry.path());
        }
      }
      if (error) throw sim::InputError("cannot list scenario directory '" + path + "'");
      if (found.empty()) throw sim::InputError("no *.yaml scenario files in '" + path + "'");
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(path, error)) {
      files.emplace_back(path);
    } else {
      throw sim::InputError("scenario path '" + path + "': no such file or directory");
    }
  }
  return files;
}

// Every file parsed and its tracker keys and criteria checked, sorted by name; a
// name used twice is refused.
std::vector<sim::Scenario> LoadSuite(const std::vector<fs::path>& files,
                                     const sim::TrackerFactory& factory,
                                     const sim::HarnessOptions& options) {
  std::vector<sim::Scenario> scenarios;
  std::map<std::string, std::string> files_by_name;
  for (const fs::path& file : files) {
    sim::Scenario scenario = sim::LoadScenario(file);
    const auto [known, inserted] = files_by_name.emplace(scenario.name, file.string());
    if (!inserted) {
      throw sim::InputError(file.string() + ":1: name '" + scenario.name +
                            "' is also the name in " + known->second +
                            " (scenario names must be unique in a suite)");
    }
    const auto tracker = sim::MakeScenarioTracker(scenario, factory, options);
    sim::CheckCriteria(scenario, tracker->StageNames(), tracker->CounterNames());
    scenarios.push_back(std::move(scenario));
  }
  std::sort(scenarios.begin(), scenarios.end(),
            [](const sim::Scenario& a, const sim::Scenario& b) { return a.name < b.name; });
  return scenarios;
}

std::string ScenarioLine(const sim::ScenarioResult& result) {
  const std::string verdict =
      std::string(result.passed ? "passed" : "failed") + (!result.as_expected  ? " UNEXPECTED"
                                                          : result.expect_pass ? ""
                                                                               : " (expected)");
  char text[256];
  std::snprintf(text, sizeof text,
                "%-28s %-18s tip mean %7s mm  %6s%% < 20 mm  %4zu frames  %6.1f s",
                result.name.c_str(), verdict.c_str(),
                MetricFigure(result.metrics, "tip_error_mm_mean", "%.2f").c_str(),
                MetricFigure(result.metrics, "pct_frames_tip_error_below_mm.20", "%.1f").c_str(),
                result.run.frames.size(), result.run.wall_s);
  std::string line = text;
  for (const sim::CriterionResult& criterion : result.criteria) {
    if (criterion.passed || (criterion.optional && result.as_expected)) continue;
    line += "\n    " + std::string(criterion.optional ? "optional criterion " : "criterion ") +
            criterion.metric + (criterion.min ? " >= " + std::to_string(*criterion.min) : "") +
            (criterion.max ? " <= " + std::to_string(*criterion.max) : "") + " failed: value " +
            MetricFigure(result.metrics, criterion.metric, "%.3f") + " (" + criterion.where.Text() +
            ")";
  }
  return line;
}

// Runs the scenarios on `workers` threads; results in the scenarios' order, each line
// printed in that order as soon as it and all before it are done.
// rigs gets each scenario's hand, kept for the report's snapshots.
std::vector<sim::ScenarioResult> RunAll(const std::vector<sim::Scenario>& scenarios, int workers,
                                        const sim::TrackerFactory& factory,
                                        const sim::HarnessOptions& options,
                                        std::vector<std::shared_ptr<const sim::HandRig>>* rigs) {
  sim::ScenarioRigCache rig_cache;
  std::vector<std::optional<sim::ScenarioResult>> results(scenarios.size());
  rigs->clear();
  rigs->resize(scenarios.size());
  std::mutex mutex;
  size_t printed = 0;
  RunInParallel(scenarios.size(), workers, [&](size_t i) {
    std::shared_ptr<const sim::HandRig> rig = rig_cache.Get(scenarios[i].hand);
    sim::ScenarioResult result = sim::EvaluateScenario(scenarios[i], rig.get(), factory, options);
    (*rigs)[i] = std::move(rig);
    std::lock_guard<std::mutex> lock(mutex);
    results[i] = std::move(result);
    while (printed < results.size() && results[printed]) {
      std::cout << ScenarioLine(*results[printed++]) << std::endl;
    }
  });
  std::vector<sim::ScenarioResult> ordered;
  for (std::optional<sim::ScenarioResult>& result : results) ordered.push_back(std::move(*result));
  return ordered;
}

// Where the JUnit file goes: inside the report directory it is staged with it.
std::optional<fs::path> InsideReport(const fs::path& file, const fs::path& report) {
  const fs::path absolute_file = fs::absolute(file).lexically_normal();
  fs::path absolute_report = fs::absolute(report).lexically_normal();
  if (!absolute_report.has_filename()) absolute_report = absolute_report.parent_path();
  const fs::path relative = absolute_file.lexically_relative(absolute_report);
  if (relative.empty() || *relative.begin() == "..") return std::nullopt;
  return relative;
}

}  // namespace

Command AddSuiteCommand(CLI::App& parent) {
  struct Options {
    std::vector<std::string> paths;
    std::string report;
    std::string junit;
    std::string shard;
    std::vector<std::string> tracker;
    bool realtime = false;
    int threads = 1;
    bool overwrite = false;
    std::string baseline;
    bool update_baseline = false;
    sim::ComparisonTolerances tolerances;
  };
  auto options = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "suite",
      "Run every scenario of the given files and directories (each directory's *.yaml, "
      "not recursive) through the closed loop; write DIR/report.json, DIR/index.html, "
      "DIR/frames/NAME.jsonl and optionally JUnit XML. Exit 0 if every verdict is as its scenario "
      "expects, 1 if "
      "not, 2 for bad input (any bad scenario refuses the whole suite before it runs)");
  app->add_option("paths", options->paths, "Scenario files and directories")->required();
  app->add_option("--report", options->report, "Output directory")->required();
  app->add_option("--junit", options->junit,
                  "Also write JUnit XML here (inside DIR it is written with the report)");
  app->add_option("--threads", options->threads,
                  "Scenarios run in parallel (each single-threaded; with fewer scenarios than "
                  "threads, or --realtime, a scenario gets the rest)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app->add_option("--shard", options->shard,
                  "K/N: run only the scenarios whose index i in the name-sorted suite has "
                  "i % N == K - 1 (join the reports with handloop merge)");
  app->add_option("--tracker", options->tracker,
                  "Tracker setting KEY=VALUE, after each scenario's own (repeatable)")
      ->allow_extra_args(false);
  app->add_flag("--realtime", options->realtime,
                "Wall-clock sensor at each scenario's fps (scenarios run one at a time); "
                "criteria become optional");
  app->add_flag("--overwrite", options->overwrite, "Replace an existing report directory");
  app->add_option("--baseline", options->baseline,
                  "Compare the run with this committed report (as handloop compare does; "
                  "DIR/compare.md); accuracy regressions make the exit code 1");
  app->add_flag("--update-baseline", options->update_baseline,
                "Write this run's report.json to the --baseline file instead of comparing "
                "(on purpose: the tracker changed and its new results are the reference)");
  AddComparisonToleranceOptions(app, &options->tolerances);
  AddTrackerKeysFooter(app);
  return {
      app, [options] {
        const auto start = std::chrono::steady_clock::now();
        const Shard shard = ParseShard(options->shard);
        if (options->update_baseline && options->baseline.empty()) {
          throw sim::InputError("--update-baseline needs --baseline FILE (the file to rewrite)");
        }
        if (!options->baseline.empty() && shard.count > 0) {
          throw sim::InputError(
              "--baseline with --shard: a shard holds part of the suite; merge the shards "
              "(handloop merge) and compare the merged report (handloop compare)");
        }
        // Read before anything runs: a bad baseline is bad input, found at once.
        std::optional<sim::ComparedReport> baseline;
        if (!options->baseline.empty() && !options->update_baseline) {
          baseline = sim::LoadComparedReport(options->baseline);
        }
        sim::HarnessOptions harness;
        harness.clock =
            options->realtime ? sim::ClockMode::kRealtime : sim::ClockMode::kDeterministic;
        harness.tracker_overrides = options->tracker;
        const sim::TrackerFactory factory = adapter::RealTrackerFactory();
        const std::vector<sim::Scenario> suite =
            LoadSuite(ScenarioFiles(options->paths), factory, harness);
        std::vector<sim::Scenario> selected;
        for (size_t i = 0; i < suite.size(); ++i) {
          if (shard.count == 0 || static_cast<int>(i % shard.count) == shard.index - 1) {
            selected.push_back(suite[i]);
          }
        }
        const std::optional<fs::path> junit_inside =
            options->junit.empty() ? std::nullopt : InsideReport(options->junit, options->report);
        StagedDirectory output(options->report, options->overwrite);
        const int workers =
            options->realtime
                ? 1
                : std::max(1, std::min<int>(options->threads, static_cast<int>(selected.size())));
        harness.threads = std::max(1, options->threads / workers);
        std::cout << "suite: " << selected.size() << " of " << suite.size() << " scenarios"
                  << (shard.count ? " (shard " + options->shard + ")" : "") << " on " << workers
                  << " worker" << (workers == 1 ? "" : "s") << " x " << harness.threads << " thread"
                  << (harness.threads == 1 ? "" : "s") << std::endl;
        std::vector<std::shared_ptr<const sim::HandRig>> rigs;
        const std::vector<sim::ScenarioResult> results =
            RunAll(selected, workers, factory, harness, &rigs);
        const double wall_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

        sim::ReportContext context;
        context.command = "suite";
        context.clock = harness.clock;
        context.threads = options->threads;
        context.tracker_overrides = options->tracker;
        context.wall_s = wall_s;
        context.shard_index = shard.index;
        context.shard_count = shard.count;
        WriteTextFile(output.path() / "report.json", sim::ReportJson(results, context));
        std::vector<sim::HtmlScenario> pages;
        for (size_t i = 0; i < results.size(); ++i) {
          pages.push_back({&results[i], &selected[i], rigs[i].get()});
        }
        sim::WriteHtmlReport(pages, context, output.path());
        const fs::path frames = output.Subdirectory("frames");
        for (const sim::ScenarioResult& result : results) {
          WriteTextFile(frames / (result.name + ".jsonl"), sim::FramesJsonl(result));
        }
        sim::JUnitOptions junit;
        junit.wall_s = wall_s;
        if (junit_inside) {
          const fs::path path = output.path() / *junit_inside;
          fs::create_directories(path.parent_path());
          WriteTextFile(path, sim::JUnitXml(results, junit));
        }
        std::optional<sim::ReportComparison> comparison;
        if (baseline) {
          comparison = sim::CompareReports(*baseline, sim::LoadComparedReport(output.path()),
                                           options->tolerances);
          comparison->candidate_source = (fs::path(options->report) / "report.json").string();
          WriteTextFile(output.path() / "compare.md", sim::ComparisonMarkdown(*comparison));
        }
        output.Commit();
        if (!options->junit.empty() && !junit_inside) {
          const fs::path path = fs::absolute(options->junit);
          std::error_code ignored;
          fs::create_directories(path.parent_path(), ignored);
          WriteTextFileAtomically(path, sim::JUnitXml(results, junit));
        }

        int passed = 0;
        std::string unexpected;
        for (const sim::ScenarioResult& result : results) {
          passed += result.passed ? 1 : 0;
          if (!result.as_expected) unexpected += (unexpected.empty() ? "" : ", ") + result.name;
        }
        char seconds[32];
        std::snprintf(seconds, sizeof seconds, "%.1f", wall_s);
        std::cout << "suite: " << results.size() << " scenarios, " << passed << " passed, "
                  << (unexpected.empty() ? "all as expected" : "NOT as expected: " + unexpected)
                  << "; " << seconds << " s; report in " << options->report << "\n";
        if (options->update_baseline && !unexpected.empty()) {
          std::cout << "suite: baseline " << options->baseline
                    << " NOT rewritten: verdicts not as expected\n";
        } else if (options->update_baseline) {
          const fs::path file = fs::absolute(options->baseline);
          std::error_code ignored;
          fs::create_directories(file.parent_path(), ignored);
          WriteTextFileAtomically(file, ReadTextFile(fs::path(options->report) / "report.json"));
          std::cout << "suite: baseline " << options->baseline << " rewritten from this run\n";
        }
        if (comparison) {
          std::cout << "against the baseline " << options->baseline << ":\n"
                    << sim::ComparisonText(*comparison);
        }
        const bool regressed = comparison && comparison->regressions > 0;
        return unexpected.empty() && !regressed ? kExitOk : kExitCheckFailed;
      }};
}

}  // namespace handloop::cli

// handloop ablation: the paper's ablations (section 7, figures 5 and 6) on the
// simulator's analogs: which energy terms and which fusion, and how many particles and
// iterations. Every run is one scenario through the closed loop with tracker keys
// added after the scenario's own; the runs are independent and deterministic, so the
// document they make is the same on every machine (timings aside).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>

#include "sim/harness_evaluation.h"
#include "sim/harness_metrics.h"
#include "sim/input_error.h"
#include "sim/scenario_rig.h"
#include "tools/adapter/tracker_adapter.h"
#include "tools/cli/commands.h"
#include "tools/cli/parallel_runs.h"
#include "tools/cli/staged_directory.h"
#include "tools/cli/svg_plot.h"
#include "tools/cli/text_files.h"

namespace handloop::cli {
namespace {

namespace fs = std::filesystem;

// Figure 6's variants: the terms (E_sim alone or all) by the fusion; depth-only with 2
// particles as in the paper, late fusion with the default 3 (2 depth-only, 1 guided).
const std::vector<std::pair<std::string, std::vector<std::string>>>& TermVariants() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> variants = {
      {"depth-only, E_sim only",
       {"mode=depth_only", "particles=2", "weight_collision=0", "weight_limits=0",
        "weight_smoothness=0"}},
      {"depth-only, all terms", {"mode=depth_only", "particles=2"}},
      {"late fusion, E_sim only", {"weight_collision=0", "weight_limits=0", "weight_smoothness=0"}},
      {"late fusion, all terms", {}},
  };
  return variants;
}

struct AblationRun {
  size_t scenario = 0;
  std::string group;    // "terms", "particles", "iterations"
  std::string variant;  // the series
  double x = 0.0;       // the swept value (particles, iterations); 0 for "terms"
  std::vector<std::string> keys;
  sim::ScenarioResult result;
  std::vector<double> tip_errors;  // per frame, mm; NaN without a pose
};

AblationRun Planned(size_t scenario, const std::string& group, const std::string& variant, double x,
                    std::vector<std::string> keys) {
  AblationRun run;
  run.scenario = scenario;
  run.group = group;
  run.variant = variant;
  run.x = x;
  run.keys = std::move(keys);
  return run;
}

std::vector<AblationRun> PlanRuns(size_t scenarios, const std::vector<int>& particles,
                                  const std::vector<int>& iterations) {
  std::vector<AblationRun> runs;
  for (size_t s = 0; s < scenarios; ++s) {
    for (const auto& [name, keys] : TermVariants())
      runs.push_back(Planned(s, "terms", name, 0, keys));
    for (int p : particles) {
      const std::string count = "particles=" + std::to_string(p);
      runs.push_back(Planned(s, "particles", "depth-only", p, {"mode=depth_only", count}));
      // Late fusion keeps one depth-only particle beside the guided one.
      if (p >= 2) runs.push_back(Planned(s, "particles", "late fusion", p, {count}));
    }
    for (int i : iterations) {
      const std::string count = "iterations=" + std::to_string(i);
      runs.push_back(Planned(s, "iterations", "depth-only", i, {"mode=depth_only", count}));
      runs.push_back(Planned(s, "iterations", "late fusion", i, {count}));
    }
  }
  return runs;
}

std::vector<double> TipErrors(const sim::ScenarioRun& run) {
  std::vector<double> errors;
  for (const sim::FrameRecord& record : run.frames) {
    const bool scored = record.tracked && record.output.has_pose && record.annotated;
    errors.push_back(scored ? sim::MeanKeypointError(record.output.keypoints, record.truth,
                                                     sim::FingertipKeypoints())
                            : std::nan(""));
  }
  return errors;
}

void RunAll(const std::vector<sim::Scenario>& scenarios,
            const std::vector<std::shared_ptr<const sim::HandRig>>& rigs,
            const std::vector<std::string>& user_keys, int workers,
            std::vector<AblationRun>* runs) {
  const sim::TrackerFactory factory = adapter::RealTrackerFactory();
  std::mutex mutex;
  size_t done = 0;
  const bool on_terminal = isatty(STDERR_FILENO) != 0;
  RunInParallel(runs->size(), workers, [&](size_t i) {
    AblationRun& run = (*runs)[i];
    sim::HarnessOptions options;
    options.tracker_overrides = user_keys;
    options.tracker_overrides.insert(options.tracker_overrides.end(), run.keys.begin(),
                                     run.keys.end());
    run.result =
        sim::EvaluateScenario(scenarios[run.scenario], rigs[run.scenario].get(), factory, options);
    run.tip_errors = TipErrors(run.result.run);
    std::lock_guard<std::mutex> lock(mutex);
    ++done;
    if (on_terminal) std::fprintf(stderr, "ablation: %zu / %zu runs\r", done, runs->size());
  });
  if (on_terminal) std::fprintf(stderr, "\n");
}

double Metric(const AblationRun& run, const std::string& name) {
  const auto found = run.result.metrics.values.find(name);
  return found == run.result.metrics.values.end() ? std::nan("") : found->second;
}

std::string Fixed(double value, int digits = 1) {
  if (!std::isfinite(value)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

// The figure-6 table row of a run.
std::string TermsRow(const AblationRun& run) {
  std::string row = "| " + run.variant + " | " + Fixed(Metric(run, "tip_error_mm_mean"));
  for (const char* mm : {"15", "20", "25", "30"}) {
    row += " | " + Fixed(Metric(run, std::string("pct_frames_tip_error_below_mm.") + mm));
  }
  row += " | " + Fixed(Metric(run, "frames_lost"), 0) + " | " +
         Fixed(Metric(run, "counters_total.guided_winner"), 0) + " | " +
         Fixed(Metric(run, "tracker_ms_p50"), 2) + " |\n";
  return row;
}

std::vector<PlotSeries> SweepSeries(const std::vector<AblationRun>& runs, size_t scenario,
                                    const std::string& group) {
  std::vector<PlotSeries> series;
  for (const AblationRun& run : runs) {
    if (run.scenario != scenario || run.group != group) continue;
    auto found = std::find_if(series.begin(), series.end(),
                              [&](const PlotSeries& s) { return s.name == run.variant; });
    if (found == series.end()) {
      series.push_back({run.variant, {}, {}});
      found = series.end() - 1;
    }
    found->x.push_back(run.x);
    found->y.push_back(Metric(run, "tip_error_mm_mean"));
  }
  return series;
}

std::string SweepTable(const std::vector<AblationRun>& runs, size_t scenario,
                       const std::string& group) {
  std::string table =
      "| " + group + " | series | tip error mean (mm) | % frames < 20 mm | " +
      "frames lost | guided wins | tracker ms p50 |\n|---|---|---|---|---|---|---|\n";
  for (const AblationRun& run : runs) {
    if (run.scenario != scenario || run.group != group) continue;
    table += "| " + Fixed(run.x, 0) + " | " + run.variant + " | " +
             Fixed(Metric(run, "tip_error_mm_mean")) + " | " +
             Fixed(Metric(run, "pct_frames_tip_error_below_mm.20")) + " | " +
             Fixed(Metric(run, "frames_lost"), 0) + " | " +
             Fixed(Metric(run, "counters_total.guided_winner"), 0) + " | " +
             Fixed(Metric(run, "tracker_ms_p50"), 2) + " |\n";
  }
  return table;
}

void WriteDocument(const std::vector<sim::Scenario>& scenarios,
                   const std::vector<AblationRun>& runs, const std::string& command,
                   const fs::path& dir) {
  std::string md =
      "# Ablation\n\nMade by `" + command +
      "` (`handloop ablation --help`; tracker/LATE_FUSION.md discusses it). Tip error: "
      "the mean of the five fingertips' Euclidean errors per frame (paper, section "
      "7). Deterministic: the same on every machine but for the tracker's ms.\n\n";
  nlohmann::json json = nlohmann::json::array();
  for (size_t s = 0; s < scenarios.size(); ++s) {
    const std::string& name = scenarios[s].name;
    md += "## " + name + "\n\n### Terms and fusion (paper figure 6)\n\n";
    md +=
        "| variant | tip error mean (mm) | % < 15 mm | % < 20 mm | % < 25 mm | % < 30 mm | "
        "frames lost | guided wins | tracker ms p50 |\n|---|---|---|---|---|---|---|---|---|\n";
    std::vector<PlotSeries> over_time;
    for (const AblationRun& run : runs) {
      if (run.scenario != s || run.group != "terms") continue;
      md += TermsRow(run);
      PlotSeries line{run.variant, {}, run.tip_errors};
      for (size_t f = 0; f < run.tip_errors.size(); ++f) line.x.push_back(double(f));
      over_time.push_back(std::move(line));
    }
    const std::string figure6 = "figure6_" + name + ".svg";
    WriteTextFile(dir / figure6, LinePlotSvg(over_time, {name + ": tip error per frame", "frame",
                                                         "tip error (mm)", 120.0}));
    md += "\n![" + name + " error over time](" + figure6 + ")\n\n";
    for (const std::string group : {"particles", "iterations"}) {
      const std::string figure = "figure5_" + group + "_" + name + ".svg";
      WriteTextFile(dir / figure,
                    LinePlotSvg(SweepSeries(runs, s, group),
                                {name + ": tip error by " + group, group, "tip error mean (mm)"}));
      md += "### " + std::string(group == "particles" ? "Particles" : "Iterations") +
            " (paper figure 5)\n\n" + SweepTable(runs, s, group) + "\n![" + name + " by " + group +
            "](" + figure + ")\n\n";
    }
  }
  for (const AblationRun& run : runs) {
    nlohmann::json entry = {{"scenario", scenarios[run.scenario].name},
                            {"group", run.group},
                            {"variant", run.variant},
                            {"keys", run.keys},
                            {"tracker", run.result.run.tracker_description},
                            {"output_hash", run.result.metrics.output_hash}};
    if (run.group != "terms") entry["x"] = run.x;
    for (const char* metric :
         {"tip_error_mm_mean", "tip_error_mm_median", "pct_frames_tip_error_below_mm.15",
          "pct_frames_tip_error_below_mm.20", "pct_frames_tip_error_below_mm.25",
          "pct_frames_tip_error_below_mm.30", "frames_lost", "counters_total.guided_winner",
          "tracker_ms_p50"}) {
      const double value = Metric(run, metric);
      entry["metrics"][metric] = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json();
    }
    json.push_back(entry);
  }
  WriteTextFile(dir / "ablation.md", md);
  WriteTextFile(dir / "ablation.json", json.dump(1) + "\n");
}

}  // namespace

Command AddAblationCommand(CLI::App& parent) {
  struct Options {
    std::vector<std::string> scenarios;
    std::string out;
    std::vector<std::string> tracker;
    std::vector<int> particles = {1, 2, 3, 4, 5};
    std::vector<int> iterations = {5, 10, 15, 20, 25, 30};
    int threads = 2;
    bool overwrite = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "ablation",
      "The paper's ablations on the given scenarios (e.g. scenarios/flexex1_fast.yaml "
      "scenarios/random_fast.yaml): depth-only and late fusion, each with E_sim alone and "
      "with all terms (figure 6: the tip error per frame), and sweeps of particles and "
      "iterations (figure 5); writes DIR/ablation.md, DIR/ablation.json and SVG figures");
  app->add_option("scenarios", options->scenarios, "Scenario files")->required();
  app->add_option("--out", options->out, "Output directory")->required();
  app->add_option("--tracker", options->tracker,
                  "Tracker setting KEY=VALUE for every run, before each run's own (repeatable)")
      ->allow_extra_args(false);
  app->add_option("--particles", options->particles, "Particle counts swept")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app->add_option("--iterations", options->iterations, "Iteration counts swept")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app->add_option("--threads", options->threads, "Runs in parallel (each single-threaded)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app->add_flag("--overwrite", options->overwrite, "Replace an existing output directory");
  AddTrackerKeysFooter(app);
  return {app, [options] {
            std::vector<sim::Scenario> scenarios;
            std::vector<std::shared_ptr<const sim::HandRig>> rigs;
            sim::ScenarioRigCache rig_cache;
            const sim::TrackerFactory factory = adapter::RealTrackerFactory();
            for (const std::string& file : options->scenarios) {
              scenarios.push_back(sim::LoadScenario(file));
              sim::HarnessOptions check;
              check.tracker_overrides = options->tracker;
              sim::MakeScenarioTracker(scenarios.back(), factory, check);  // bad keys: now
              rigs.push_back(rig_cache.Get(scenarios.back().hand));
            }
            StagedDirectory output(options->out, options->overwrite);
            std::vector<AblationRun> runs =
                PlanRuns(scenarios.size(), options->particles, options->iterations);
            RunAll(scenarios, rigs, options->tracker, options->threads, &runs);
            std::string command = "handloop ablation";
            for (const std::string& file : options->scenarios) {
              command += " " + fs::path(file).filename().string();
            }
            for (const std::string& key : options->tracker) command += " --tracker " + key;
            WriteDocument(scenarios, runs, command, output.path());
            output.Commit();
            std::cout << "ablation: " << runs.size() << " runs; " << options->out << "/ablation.md"
                      << std::endl;
            return kExitOk;
          }};
}

}  // namespace handloop::cli

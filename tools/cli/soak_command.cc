// handloop soak: a long closed-loop run watching resident memory and time per frame
// (sim/soak.h); writes DIR/soak.json, DIR/soak.md and two SVG charts.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "sim/harness.h"
#include "sim/internal/json_lines.h"
#include "sim/scenario_rig.h"
#include "sim/soak.h"
#include "tools/adapter/tracker_adapter.h"
#include "tools/cli/commands.h"
#include "tools/cli/staged_directory.h"
#include "tools/cli/svg_plot.h"
#include "tools/cli/text_files.h"

namespace handloop::cli {
namespace {

using nlohmann::json;
using sim::internal::NumberOrNull;

constexpr int kBlockFrames = 100;  // frames per entry of the report's series

std::string Fixed(double value, int digits = 2) {
  if (!std::isfinite(value)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

// Per block of kBlockFrames: the largest RSS and the mean times of tracked frames.
struct Block {
  int first = 0;
  double rss_max_mb = 0.0, tracker_ms = 0.0, frame_ms = 0.0, tip_error_mm = 0.0;
  int lost = 0;
};

std::vector<Block> Blocks(const sim::SoakResult& result) {
  std::vector<Block> blocks;
  const int n = static_cast<int>(result.frames.size());
  for (int first = 0; first < n; first += kBlockFrames) {
    Block block;
    block.first = first;
    int tracked = 0, scored = 0;
    for (int i = first; i < std::min(n, first + kBlockFrames); ++i) {
      const sim::SoakFrame& f = result.frames[i];
      block.rss_max_mb = std::max<double>(block.rss_max_mb, f.rss_mb);
      block.lost += f.lost;
      if (!f.delivered) continue;
      ++tracked;
      block.tracker_ms += f.tracker_ms;
      block.frame_ms += f.frame_ms;
      if (std::isfinite(f.tip_error_mm)) {
        ++scored;
        block.tip_error_mm += f.tip_error_mm;
      }
    }
    const double nan = std::nan("");
    block.tracker_ms = tracked ? block.tracker_ms / tracked : nan;
    block.frame_ms = tracked ? block.frame_ms / tracked : nan;
    block.tip_error_mm = scored ? block.tip_error_mm / scored : nan;
    blocks.push_back(block);
  }
  return blocks;
}

json SoakJson(const sim::Scenario& scenario, const sim::SoakOptions& options,
              const sim::SoakResult& r, const std::string& tracker) {
  json blocks = json::array();
  for (const Block& b : Blocks(r)) {
    blocks.push_back({{"first_frame", b.first},
                      {"rss_max_mb", NumberOrNull(b.rss_max_mb)},
                      {"tracker_ms_mean", NumberOrNull(b.tracker_ms)},
                      {"frame_ms_mean", NumberOrNull(b.frame_ms)},
                      {"tip_error_mm_mean", NumberOrNull(b.tip_error_mm)},
                      {"frames_lost", b.lost}});
  }
  return {
      {"schema_version", 1},
      {"tool", "handloop"},
      {"command", "soak"},
      {"scenario", scenario.name},
      {"file", scenario.source.file},
      {"tracker", tracker},
      {"frames", static_cast<int>(r.frames.size())},
      {"warmup_frames", r.warmup_frames},
      {"bounds",
       {{"rss_growth_mb", options.rss_growth_bound_mb}, {"time_drift", options.time_drift_bound}}},
      {"rss_mb",
       {{"start", r.rss_start_mb},
        {"warm", r.rss_warm_mb},
        {"end", r.rss_end_mb},
        {"max", r.rss_max_mb},
        {"growth_after_warmup", r.rss_growth_mb}}},
      {"tracker_ms_mean",
       {{"first", NumberOrNull(r.tracker_ms_first)}, {"last", NumberOrNull(r.tracker_ms_last)}}},
      {"frame_ms_mean",
       {{"first", NumberOrNull(r.frame_ms_first)}, {"last", NumberOrNull(r.frame_ms_last)}}},
      {"evaluations_per_frame_mean",
       {{"first", NumberOrNull(r.evaluations_first)}, {"last", NumberOrNull(r.evaluations_last)}}},
      {"time_drift", NumberOrNull(r.time_drift)},
      {"frames_lost", r.frames_lost},
      {"tip_error_mm_mean", NumberOrNull(r.tip_error_mm_mean)},
      {"verdict", {{"rss_flat", r.rss_flat}, {"time_flat", r.time_flat}, {"passed", r.rss_flat}}},
      {"wall_s", r.wall_s},
      {"blocks", blocks}};
}

std::string SoakMarkdown(const sim::Scenario& scenario, const sim::SoakOptions& options,
                         const sim::SoakResult& r) {
  const int n = static_cast<int>(r.frames.size());
  const int tenth = std::max(1, n / 10);
  std::string md = "# Soak: " + scenario.name + "\n\n";
  md += "**Verdict: " + std::string(r.rss_flat ? "passed" : "FAILED") + "**: resident memory " +
        (r.rss_flat ? "stays flat" : "grows") + " (growth after warm-up " + Fixed(r.rss_growth_mb) +
        " MB, bound " + Fixed(options.rss_growth_bound_mb) + " MB). Tracker time per frame " +
        (r.time_flat ? "does not drift" : "DRIFTS") + " (" + Fixed(100.0 * r.time_drift, 1) +
        "%, bound " + Fixed(100.0 * options.time_drift_bound, 0) +
        "%; wall clock on a shared machine, so reported, never gating).\n\n";
  md += std::to_string(n) + " frames (" + std::to_string(r.warmup_frames) + " of warm-up) in " +
        Fixed(r.wall_s, 1) + " s; " + std::to_string(r.frames_lost) +
        " frames lost, tip error mean " + Fixed(r.tip_error_mm_mean) + " mm.\n\n";
  md += "| figure | value |\n|---|---|\n";
  md += "| RSS after frame 1 | " + Fixed(r.rss_start_mb) + " MB |\n";
  md += "| RSS at the end of warm-up (reference) | " + Fixed(r.rss_warm_mb) + " MB |\n";
  md += "| RSS at the end | " + Fixed(r.rss_end_mb) + " MB |\n";
  md += "| RSS max | " + Fixed(r.rss_max_mb) + " MB |\n";
  md += "| RSS growth after warm-up (max - reference) | " + Fixed(r.rss_growth_mb) + " MB |\n";
  md += "| tracker ms, frames " + std::to_string(r.warmup_frames) + "-" +
        std::to_string(r.warmup_frames + tenth - 1) + " | " + Fixed(r.tracker_ms_first, 3) + " |\n";
  md += "| tracker ms, last " + std::to_string(tenth) + " frames | " + Fixed(r.tracker_ms_last, 3) +
        " |\n";
  md += "| frame ms (simulation + tracker), same spans | " + Fixed(r.frame_ms_first, 3) + " / " +
        Fixed(r.frame_ms_last, 3) + " |\n";
  md += "| evaluations per frame (deterministic), same spans | " + Fixed(r.evaluations_first, 1) +
        " / " + Fixed(r.evaluations_last, 1) + " |\n\n";
  md += "![resident memory](rss.svg)\n\n![time per frame](time.svg)\n";
  return md;
}

void WriteCharts(const sim::SoakResult& r, const std::filesystem::path& dir) {
  PlotSeries rss{"RSS max (MB)", {}, {}};
  PlotSeries tracker{"tracker (ms)", {}, {}};
  PlotSeries frame{"simulation + tracker (ms)", {}, {}};
  for (const Block& b : Blocks(r)) {
    rss.x.push_back(b.first);
    rss.y.push_back(b.rss_max_mb);
    tracker.x.push_back(b.first);
    tracker.y.push_back(b.tracker_ms);
    frame.x.push_back(b.first);
    frame.y.push_back(b.frame_ms);
  }
  WriteTextFile(dir / "rss.svg",
                LinePlotSvg({rss}, {"resident memory per 100 frames", "frame", "MB", 0.0}));
  WriteTextFile(
      dir / "time.svg",
      LinePlotSvg({tracker, frame}, {"mean time per frame, per 100 frames", "frame", "ms", 0.0}));
}

}  // namespace

Command AddSoakCommand(CLI::App& parent) {
  struct Options {
    std::string scenario;
    std::string report;
    sim::SoakOptions soak;
    std::vector<std::string> tracker;
    bool overwrite = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "soak",
      "Run a scenario (looped) for many frames in the closed loop, recording resident memory "
      "and time per frame; write DIR/soak.json, DIR/soak.md, DIR/rss.svg, DIR/time.svg. Exit 0 "
      "if memory stays flat after warm-up, 1 if not, 2 for bad input");
  app->add_option("scenario", options->scenario, "Scenario file (YAML)")->required();
  app->add_option("--report", options->report, "Output directory")->required();
  app->add_option("--frames", options->soak.frames, "Frames to run")
      ->capture_default_str()
      ->check(CLI::Range(10, 10000000));
  app->add_option("--warmup-frames", options->soak.warmup_frames,
                  "Frames before the memory reference (0: a tenth of --frames)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app->add_option("--rss-growth-mb", options->soak.rss_growth_bound_mb,
                  "Largest allowed growth of resident memory after warm-up")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app->add_option("--time-drift", options->soak.time_drift_bound,
                  "Largest reported-as-flat growth of the mean tracker time, last tenth vs the "
                  "tenth after warm-up (wall clock: never gating)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app->add_option("--threads", options->soak.threads, "Renderer, sensor and tracker threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app->add_option("--tracker", options->tracker, "Tracker setting KEY=VALUE (repeatable)")
      ->allow_extra_args(false);
  app->add_flag("--overwrite", options->overwrite, "Replace an existing report directory");
  return {
      app, [options] {
        const sim::Scenario scenario = sim::LoadScenario(options->scenario);
        if (options->soak.warmup_frames >= options->soak.frames) {
          throw sim::InputError("--warmup-frames " + std::to_string(options->soak.warmup_frames) +
                                ": must be less than --frames");
        }
        sim::HarnessOptions harness;
        harness.threads = options->soak.threads;
        harness.tracker_overrides = options->tracker;
        StagedDirectory output(options->report, options->overwrite);
        const auto tracker =
            sim::MakeScenarioTracker(scenario, adapter::RealTrackerFactory(), harness);
        const sim::HandRig rig = sim::BuildScenarioRig(scenario.hand);
        const sim::SoakResult result = sim::RunSoak(scenario, rig, tracker.get(), options->soak);
        const std::string description = tracker->Description();
        WriteTextFile(output.path() / "soak.json",
                      SoakJson(scenario, options->soak, result, description).dump(1) + "\n");
        WriteTextFile(output.path() / "soak.md", SoakMarkdown(scenario, options->soak, result));
        WriteCharts(result, output.path());
        output.Commit();
        std::cout << "soak " << scenario.name << ": " << result.frames.size() << " frames in "
                  << Fixed(result.wall_s, 1) << " s; RSS " << Fixed(result.rss_start_mb) << " -> "
                  << Fixed(result.rss_end_mb) << " MB (max " << Fixed(result.rss_max_mb)
                  << ", growth after warm-up " << Fixed(result.rss_growth_mb) << " MB, bound "
                  << Fixed(options->soak.rss_growth_bound_mb) << "); tracker "
                  << Fixed(result.tracker_ms_first, 3) << " -> " << Fixed(result.tracker_ms_last, 3)
                  << " ms (drift " << Fixed(100.0 * result.time_drift, 1) << "%); "
                  << (result.rss_flat ? "passed" : "FAILED: memory grows") << "; report in "
                  << options->report << "\n";
        return result.rss_flat ? kExitOk : kExitCheckFailed;
      }};
}

}  // namespace handloop::cli

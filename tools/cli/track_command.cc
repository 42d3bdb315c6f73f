// handloop track: the real tracker on a recorded depth sequence (sim/recording.h),
// scored like a scenario when annotations are given; writes report.json,
// frames.jsonl and index.html (sim/HARNESS.md, "Recorded depth").
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "sim/harness_html.h"
#include "sim/harness_metrics.h"
#include "sim/harness_report.h"
#include "sim/input_error.h"
#include "sim/recording.h"
#include "tools/adapter/tracker_adapter.h"
#include "tools/cli/commands.h"
#include "tools/cli/staged_directory.h"
#include "tools/cli/text_files.h"
#include "tracker/tracker_config.h"

namespace handloop::cli {
namespace {

namespace fs = std::filesystem;

// The recording's name: its directory's, with or without a trailing slash.
std::string RecordingName(const fs::path& dir) {
  fs::path normal = fs::absolute(dir).lexically_normal();
  if (normal.filename().empty()) normal = normal.parent_path();
  return normal.filename().string();
}

}  // namespace

void AddTrackerKeysFooter(CLI::App* app) {
  app->footer(
      "Tracker settings (--tracker KEY=VALUE; a scenario's `tracker:` map takes the "
      "same keys):\n" +
      tracker::TrackerKeysHelp());
}

Command AddTrackCommand(CLI::App& parent) {
  struct Options {
    std::string input;
    std::string intrinsics;
    std::string annotations;
    std::string report;
    double fps = 0.0;
    std::vector<std::string> tracker;
    int threads = 1;
    bool overwrite = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "track",
      "Run the tracker on a recorded depth sequence (our render/dataset layout with "
      "frames.jsonl, Dexter1's tof/depth/*.png, or a folder of 16-bit depth PNGs) and write "
      "DIR/report.json, DIR/frames.jsonl and DIR/index.html; with --annotations, score it with "
      "the closed loop's metrics. Exit 0, or 2 for bad input");
  app->add_option("--input", options->input, "Recording directory")->required();
  app->add_option("--intrinsics", options->intrinsics,
                  "YAML/JSON file with width, height, fx, fy, cx, cy (default: the recording's "
                  "frames.jsonl, else the Senz3D of DESIGN.md)");
  app->add_option("--annotations", options->annotations,
                  "Ground truth for scoring: our JSON lines (frame, keypoints_camera_mm) or "
                  "Dexter1's Pos3D.txt");
  app->add_option("--fps", options->fps,
                  "Frame rate of a recording without timestamps (default: Dexter1 25, a PNG "
                  "folder 30)")
      ->check(CLI::Range(0.1, 10000.0));
  app->add_option("--report", options->report, "Output directory")->required();
  app->add_option("--tracker", options->tracker, "Tracker setting KEY=VALUE (repeatable)")
      ->allow_extra_args(false);
  app->add_option("--threads", options->threads, "Tracker threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app->add_flag("--overwrite", options->overwrite, "Replace an existing report directory");
  AddTrackerKeysFooter(app);
  return {app, [options] {
            const auto start = std::chrono::steady_clock::now();
            sim::Recording recording = sim::LoadRecording(options->input, options->fps);
            if (!options->intrinsics.empty()) {
              recording.intrinsics = sim::LoadIntrinsics(options->intrinsics);
              recording.intrinsics_from_recording = false;
            }
            std::optional<sim::Annotations> annotations;
            if (!options->annotations.empty()) {
              annotations = sim::LoadAnnotations(options->annotations,
                                                 static_cast<int>(recording.frames.size()));
            }
            sim::TrackerRequest request;
            request.intrinsics = recording.intrinsics;
            request.scenario_file = options->input;
            request.command_line_overrides = options->tracker;
            request.threads = options->threads;
            const auto tracker = adapter::RealTrackerFactory()(request);
            StagedDirectory output(options->report, options->overwrite);

            sim::ScenarioResult result;
            result.name = RecordingName(options->input);
            result.file = options->input;
            result.run = sim::TrackRecording(recording, annotations ? &*annotations : nullptr,
                                             tracker.get());
            result.metrics = sim::ComputeMetrics(result.run, recording.fps);
            result.passed = result.as_expected = true;  // no criteria: nothing to fail

            sim::ReportContext context;
            context.command = "track";
            context.threads = options->threads;
            context.tracker_overrides = options->tracker;
            context.wall_s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            WriteTextFile(output.path() / "report.json", sim::ReportJson({result}, context));
            WriteTextFile(output.path() / "frames.jsonl", sim::FramesJsonl(result));
            sim::HtmlScenario page;
            page.result = &result;
            page.recording = &recording;
            sim::WriteHtmlReport({page}, context, output.path());
            output.Commit();

            const sim::ScenarioMetrics& metrics = result.metrics;
            std::cout << "track " << result.name << " (" << recording.layout << " layout, "
                      << recording.frames.size() << " frames at " << recording.fps
                      << " fps): tracked " << MetricFigure(metrics, "frames_tracked", "%.0f")
                      << ", lost " << MetricFigure(metrics, "frames_lost", "%.0f")
                      << ", tracker p95 " << MetricFigure(metrics, "tracker_ms_p95") << " ms";
            if (annotations) {
              std::cout << "; " << MetricFigure(metrics, "frames_scored", "%.0f")
                        << " frames scored (" << annotations->format << "): tip error mean "
                        << MetricFigure(metrics, "tip_error_mm_mean") << " mm, "
                        << MetricFigure(metrics, "pct_frames_tip_error_below_mm.20") << "% < 20 mm";
            }
            std::cout << "; report in " << options->report << "\n";
            return kExitOk;
          }};
}

}  // namespace handloop::cli

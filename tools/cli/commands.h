// Subcommands of the handloop program. Each Add*Command registers its options on the
// parent app and returns the function that runs it after a successful parse.
//
// Exit codes of the program: 0 ok, 1 a check failed, 2 bad input or usage. A command
// signals bad input by throwing sim::InputError.
#ifndef HANDLOOP_TOOLS_CLI_COMMANDS_H_
#define HANDLOOP_TOOLS_CLI_COMMANDS_H_

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "sim/harness_metrics.h"
#include "sim/report_comparison.h"

namespace handloop::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;
inline constexpr int kExitBadInput = 2;

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command AddMeshCommand(CLI::App& parent);
Command AddRenderCommand(CLI::App& parent);
Command AddDemoCommand(CLI::App& parent);
Command AddRunCommand(CLI::App& parent);
Command AddSuiteCommand(CLI::App& parent);
Command AddMergeCommand(CLI::App& parent);
Command AddCompareCommand(CLI::App& parent);
Command AddTrackCommand(CLI::App& parent);
Command AddDatasetCommand(CLI::App& parent);
Command AddTrainForestCommand(CLI::App& parent);
Command AddMergeForestCommand(CLI::App& parent);
Command AddEvalForestCommand(CLI::App& parent);
Command AddAblationCommand(CLI::App& parent);
Command AddSoakCommand(CLI::App& parent);

// The tracker's KEY=VALUE settings as a help footer (run, suite, track).
void AddTrackerKeysFooter(CLI::App* app);

// A metric of a run for the console: printf `format` of its value, "n/a" when the run
// has no such metric or it is not finite (run, suite, track).
std::string MetricFigure(const sim::ScenarioMetrics& metrics, const std::string& name,
                         const char* format = "%.2f");

// compare's tolerance options, shared with suite --baseline.
void AddComparisonToleranceOptions(CLI::App* app, sim::ComparisonTolerances* tolerances);

}  // namespace handloop::cli

#endif  // HANDLOOP_TOOLS_CLI_COMMANDS_H_

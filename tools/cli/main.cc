// handloop: closed-loop simulation and regression harness for a depth hand tracker.
#include <iostream>
#include <vector>

#include "sim/input_error.h"
#include "tools/cli/commands.h"

int main(int argc, char** argv) {
  using namespace handloop::cli;
  CLI::App app{
      "handloop: renders posed hand meshes as a time-of-flight depth camera would see them,\n"
      "runs the tracker on them in a closed loop and scores it against the ground truth,\n"
      "for regression tests and training data of a depth hand tracker.\n"
      "Exit codes: 0 ok, 1 a check failed, 2 bad input or usage."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "handloop 0.1.0");
  const std::vector<Command> commands = {
      AddMeshCommand(app),        AddRenderCommand(app),      AddDemoCommand(app),
      AddRunCommand(app),         AddSuiteCommand(app),       AddMergeCommand(app),
      AddCompareCommand(app),     AddTrackCommand(app),       AddDatasetCommand(app),
      AddTrainForestCommand(app), AddMergeForestCommand(app), AddEvalForestCommand(app),
      AddAblationCommand(app),    AddSoakCommand(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForVersion& version) {
    return app.exit(version);
  } catch (const CLI::ParseError& error) {
    app.exit(error);
    return kExitBadInput;
  }
  for (const Command& command : commands) {
    if (!command.app->parsed()) continue;
    try {
      return command.run();
    } catch (const handloop::sim::InputError& error) {
      std::cerr << "handloop " << command.app->get_name() << ": error: " << error.what() << "\n";
      return kExitBadInput;
    } catch (const std::exception& error) {
      // Not a known kind of bad input, but most likely still caused by one (a library
      // refusing a file): report it the same way, after every destructor has run.
      std::cerr << "handloop " << command.app->get_name() << ": error: " << error.what() << "\n";
      return kExitBadInput;
    }
  }
  return kExitBadInput;
}

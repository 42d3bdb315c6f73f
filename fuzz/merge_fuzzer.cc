// Shard reports as `handloop merge` reads them (tools/cli/merge_command.cc), through
// the command itself: report.json and, after the first NUL byte of the input, the
// frames.jsonl beside it. The merged report goes to a fresh scratch folder.
#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <iostream>

#include "fuzz/fuzz_files.h"
#include "sim/input_error.h"
#include "tools/cli/commands.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = handloop::fuzz;
  fuzz::ClearScratchDirectory();
  const auto* separator = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  const std::size_t report_size = separator ? separator - data : size;
  fuzz::WriteScratchFile("shard/report.json", data, report_size);
  if (separator) {
    fuzz::WriteScratchFile("shard/frames.jsonl", separator + 1, size - report_size - 1);
  }
  CLI::App app;
  const handloop::cli::Command merge = handloop::cli::AddMergeCommand(app);
  const std::string shard = (fuzz::ScratchDirectory() / "shard").string();
  const std::string out = (fuzz::ScratchDirectory() / "merged").string();
  // "merge SHARD --report OUT", in the reverse order CLI11 takes a vector in.
  std::vector<std::string> arguments = {out, "--report", shard, "merge"};
  app.parse(arguments);
  // The command prints a summary line per merge: silenced.
  std::cout.setstate(std::ios::failbit);
  try {
    merge.run();
  } catch (const handloop::sim::InputError&) {
  }
  std::cout.clear();
  return 0;
}

// handloop merge: joins the reports of suite shards (or of any runs over disjoint
// scenarios) into the report one run over all of them gives: the scenarios in name
// order with their metrics, criteria and output hashes untouched, the summary
// recomputed, and every scenario's frames (sim/HARNESS.md, "Suites").
#include <algorithm>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "sim/harness_report.h"
#include "sim/input_error.h"
#include "sim/internal/json_lines.h"
#include "tools/cli/commands.h"
#include "tools/cli/staged_directory.h"
#include "tools/cli/text_files.h"

namespace handloop::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using sim::internal::BooleanMember;
using sim::internal::Member;

struct ShardReport {
  fs::path dir;
  json report;
};

ShardReport ReadShard(const fs::path& dir) {
  const fs::path file = dir / "report.json";
  if (!fs::is_regular_file(file)) {
    throw sim::InputError("'" + dir.string() + "': no report.json (not a report directory)");
  }
  ShardReport shard{dir, {}};
  try {
    shard.report = json::parse(ReadTextFile(file));
  } catch (const json::exception& error) {
    throw sim::InputError(file.string() + ": not JSON: " + error.what());
  }
  if (!shard.report.is_object()) throw sim::InputError(file.string() + ": not a handloop report");
  const json& version = shard.report["schema_version"];
  if (!version.is_number_integer() || version.get<int>() != sim::kReportSchemaVersion) {
    throw sim::InputError(file.string() + ": schema_version " + version.dump() +
                          ", this handloop reads " + std::to_string(sim::kReportSchemaVersion));
  }
  if (shard.report["tool"] != "handloop" || !shard.report["scenarios"].is_array()) {
    throw sim::InputError(file.string() + ": not a handloop report");
  }
  // What the merge reads later, checked here so every problem names this file.
  for (const json& scenario : shard.report["scenarios"]) {
    const json& name = Member(scenario, "name");
    // Names become file names (frames/NAME.jsonl): only scenario names, as the parser
    // allows them ([a-z0-9_]+), never a path out of the output directory.
    if (!name.is_string() || name.get<std::string>().empty() ||
        name.get<std::string>().find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") !=
            std::string::npos) {
      throw sim::InputError(file.string() + ": a scenario without a name of [a-z0-9_]+");
    }
    BooleanMember(scenario, "passed", false, file.string());
    BooleanMember(scenario, "as_expected", false, file.string());
  }
  const json& info = Member(shard.report, "shard");
  if (shard.report.contains("shard") &&
      (!Member(info, "index").is_number_integer() || !Member(info, "count").is_number_integer())) {
    throw sim::InputError(file.string() + ": 'shard' needs an integer index and count");
  }
  return shard;
}

// The same build, clock mode and command-line tracker settings, or the shards are not
// parts of one suite run.
void CheckCompatible(const ShardReport& first, const ShardReport& other) {
  for (const char* key : {"build", "mode", "tracker_overrides"}) {
    if (Member(first.report, key) == Member(other.report, key)) continue;
    throw sim::InputError((other.dir / "report.json").string() + ": " + key + " " +
                          Member(other.report, key).dump() + " differs from " +
                          (first.dir / "report.json").string() + "'s " +
                          Member(first.report, key).dump() +
                          " (shards of one suite come from one build and settings)");
  }
  if (first.report.contains("shard") != other.report.contains("shard")) {
    throw sim::InputError("'" + other.dir.string() + "' and '" + first.dir.string() +
                          "': one is a shard and the other is not");
  }
}

// Every shard of the same count, each once, none missing.
void CheckShards(const std::vector<ShardReport>& shards) {
  if (!shards.front().report.contains("shard")) return;
  const int count = Member(shards.front().report, "shard")["count"].get<int>();
  std::map<int, fs::path> seen;
  for (const ShardReport& shard : shards) {
    const json& info = Member(shard.report, "shard");
    const int index = info["index"].get<int>();
    if (info["count"].get<int>() != count) {
      throw sim::InputError("'" + shard.dir.string() + "': shard " + std::to_string(index) + "/" +
                            std::to_string(info["count"].get<int>()) + ", but '" +
                            shards.front().dir.string() + "' is one of " + std::to_string(count));
    }
    const auto [known, inserted] = seen.emplace(index, shard.dir);
    if (!inserted) {
      throw sim::InputError("'" + shard.dir.string() + "' and '" + known->second.string() +
                            "' are both shard " + std::to_string(index) + "/" +
                            std::to_string(count));
    }
  }
  std::string missing;
  for (int index = 1; index <= count; ++index) {
    if (!seen.count(index)) missing += " " + std::to_string(index) + "/" + std::to_string(count);
  }
  if (!missing.empty()) throw sim::InputError("missing shards:" + missing);
}

// A scenario's frames in a shard: frames/NAME.jsonl (suite), or frames.jsonl (run).
fs::path FramesFile(const ShardReport& shard, const std::string& name) {
  const fs::path suite_frames = shard.dir / "frames" / (name + ".jsonl");
  if (fs::is_regular_file(suite_frames)) return suite_frames;
  const fs::path run_frames = shard.dir / "frames.jsonl";
  if (Member(shard.report, "scenarios").size() == 1 && fs::is_regular_file(run_frames)) {
    return run_frames;
  }
  throw sim::InputError("'" + shard.dir.string() + "': no frames for scenario '" + name + "' (" +
                        suite_frames.string() + ")");
}

}  // namespace

Command AddMergeCommand(CLI::App& parent) {
  struct Options {
    std::vector<std::string> shards;
    std::string report;
    bool overwrite = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "merge",
      "Join suite shard reports (handloop suite --shard K/N) into the report one run over "
      "every scenario gives: DIR/report.json and DIR/frames/. Refuses overlapping scenarios, "
      "missing shards and reports of other builds, schemas or settings (exit 2). Exit 0 if "
      "every verdict is as expected, 1 if not");
  app->add_option("shards", options->shards, "Report directories of the shards")->required();
  app->add_option("--report", options->report, "Output directory")->required();
  app->add_flag("--overwrite", options->overwrite, "Replace an existing report directory");
  return {
      app, [options] {
        std::vector<ShardReport> shards;
        for (const std::string& dir : options->shards) shards.push_back(ReadShard(dir));
        for (const ShardReport& shard : shards) CheckCompatible(shards.front(), shard);
        CheckShards(shards);

        // name -> (scenario, frames file); a name twice is an overlap.
        std::map<std::string, std::pair<json, fs::path>> scenarios;
        std::map<std::string, fs::path> owner;
        double wall_s = 0.0;
        for (const ShardReport& shard : shards) {
          for (const json& scenario : Member(shard.report, "scenarios")) {
            const std::string name = Member(scenario, "name").get<std::string>();
            const auto [known, inserted] = owner.emplace(name, shard.dir);
            if (!inserted) {
              throw sim::InputError("scenario '" + name + "' is in both '" +
                                    known->second.string() + "' and '" + shard.dir.string() +
                                    "' (overlapping shards)");
            }
            scenarios.emplace(name, std::make_pair(scenario, FramesFile(shard, name)));
          }
          const json& shard_wall_s = Member(Member(shard.report, "summary"), "wall_s");
          if (shard_wall_s.is_number()) wall_s = std::max(wall_s, shard_wall_s.get<double>());
        }

        json merged = shards.front().report;
        merged.erase("shard");
        merged["command"] = "suite";
        json list = json::array();
        json unexpected = json::array();
        int passed = 0, as_expected = 0;
        for (const auto& [name, entry] : scenarios) {  // std::map: name order
          const json& scenario = entry.first;
          list.push_back(scenario);
          passed += BooleanMember(scenario, "passed", false, "") ? 1 : 0;
          const bool expected = BooleanMember(scenario, "as_expected", false, "");
          as_expected += expected ? 1 : 0;
          if (!expected) unexpected.push_back(name);
        }
        merged["scenarios"] = list;
        merged["summary"] = {{"scenarios", list.size()},
                             {"passed", passed},
                             {"as_expected", as_expected},
                             {"unexpected", unexpected},
                             {"all_as_expected", unexpected.empty()},
                             {"wall_s", wall_s}};

        StagedDirectory output(options->report, options->overwrite);
        WriteTextFile(output.path() / "report.json", merged.dump(2) + "\n");
        const fs::path frames = output.Subdirectory("frames");
        for (const auto& [name, entry] : scenarios) {
          std::error_code error;
          fs::copy_file(entry.second, frames / (name + ".jsonl"), error);
          if (error) {
            throw sim::InputError("cannot copy " + entry.second.string() + ": " + error.message());
          }
        }
        output.Commit();
        std::cout << "merge: " << shards.size() << " reports, " << list.size() << " scenarios, "
                  << passed << " passed, "
                  << (unexpected.empty() ? std::string("all as expected")
                                         : "NOT as expected: " + unexpected.dump())
                  << "; report in " << options->report << "\n";
        return unexpected.empty() ? kExitOk : kExitCheckFailed;
      }};
}

}  // namespace handloop::cli

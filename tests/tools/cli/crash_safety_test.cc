// Crash safety (issue 7): `handloop dataset` and `handloop suite` killed with SIGKILL
// at seeded random moments and started again never leave a file that looks complete
// but is not: dataset items listed in the manifest verify against their checksums,
// reports are absent or whole; and the resumed dataset equals an uninterrupted one.
//
// The kill moments are drawn from a seeded generator, but where in the program they
// land depends on the machine's speed: the checks hold wherever they land, so the
// test never depends on the wall clock for its verdict.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "sim/internal/dataset_checksum.h"
#include "tests/tools/cli/cli_runner.h"

namespace handloop::cli::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr int kKills = 4;

// splitmix64: the test's own seeded stream of kill moments.
double UniformFromSeed(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) / 9007199254740992.0;
}

struct Outcome {
  bool killed = false;
  int exit_code = -1;
  double seconds = 0.0;
};

// Runs handloop with arguments; SIGKILL after `after_s` seconds if still running
// (never when after_s < 0).
Outcome RunAndKill(const std::vector<std::string>& arguments, double after_s, const fs::path& log) {
  std::vector<std::string> args = {HANDLOOP_CLI};
  args.insert(args.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  const Clock::time_point start = Clock::now();
  const pid_t pid = fork();
  if (pid < 0) {
    ADD_FAILURE() << "fork failed";
    return {};
  }
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  Outcome outcome;
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (done == pid) break;
    if (after_s >= 0 && elapsed >= after_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  outcome.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  outcome.killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return outcome;
}

bool Hidden(const fs::path& path) { return path.filename().string().rfind('.', 0) == 0; }

// Every visible regular file under dir, relative, with its bytes.
std::map<std::string, std::string> VisibleFiles(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
       ++it) {
    if (Hidden(it->path())) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file()) files[fs::relative(it->path(), dir).string()] = ReadText(it->path());
  }
  return files;
}

std::string SortedLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::sort(lines.begin(), lines.end());
  std::string sorted;
  for (const std::string& line : lines) sorted += line + "\n";
  return sorted;
}

int HiddenEntries(const fs::path& dir) {
  int hidden = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) hidden += Hidden(entry.path());
  return hidden;
}

// A dataset directory after a kill: whatever looks complete is.
void ExpectDatasetConsistent(const fs::path& dir) {
  if (!fs::exists(dir)) return;
  for (const auto& [name, bytes] : VisibleFiles(dir)) {
    SCOPED_TRACE(name);
    const fs::path path(name);
    if (path.extension() == ".png") {
      const cv::Mat image = cv::imdecode(
          cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())),
          cv::IMREAD_UNCHANGED);
      EXPECT_EQ(image.size(), cv::Size(320, 240)) << "a PNG that does not decode";
    } else if (path.extension() == ".json") {
      EXPECT_TRUE(json::accept(bytes)) << "JSON that does not parse";
    } else if (path.extension() == ".jsonl") {
      // A shard manifest may end in a line torn by the kill (dropped on resume); every
      // whole line parses, and every listed file matches its checksum.
      size_t start = 0;
      int lines = 0;
      while (true) {
        const size_t end = bytes.find('\n', start);
        if (end == std::string::npos) {
          EXPECT_TRUE(path.parent_path() == "manifest" || start == bytes.size())
              << "a torn line in a finished file";
          break;
        }
        const std::string line = bytes.substr(start, end - start);
        start = end + 1;
        ++lines;
        ASSERT_TRUE(json::accept(line)) << line;
        if (path.parent_path() != "manifest") continue;
        const json listed = json::parse(line);  // outlives the loop over its items
        for (const auto& [key, entry] : listed.items()) {
          if (!entry.is_object()) continue;
          const fs::path file = dir / entry.at("path").get<std::string>();
          ASSERT_TRUE(fs::exists(file)) << file << " is listed but absent";
          EXPECT_EQ(sim::internal::DatasetChecksum(ReadText(file)),
                    entry.at(sim::internal::kDatasetChecksumKey).get<std::string>())
              << file;
        }
      }
      if (name == "manifest.jsonl") {
        EXPECT_GT(lines, 0);
      }
    }
  }
}

// A report directory or file after a kill: absent, or whole.
void ExpectReportAbsentOrWhole(const fs::path& dir, const fs::path& junit) {
  if (fs::exists(dir)) {
    EXPECT_TRUE(json::accept(ReadText(dir / "report.json"))) << dir;
    const std::string html = ReadText(dir / "index.html");
    EXPECT_NE(html.find("</html>"), std::string::npos) << "index.html is cut short";
    int frame_files = 0;
    for (const auto& entry : fs::directory_iterator(dir / "frames")) {
      ++frame_files;
      const std::string text = ReadText(entry.path());
      ASSERT_FALSE(text.empty());
      EXPECT_EQ(text.back(), '\n') << entry.path();
    }
    EXPECT_EQ(frame_files, 2);
  }
  if (fs::exists(junit)) {
    const std::string xml = ReadText(junit);
    EXPECT_EQ(xml.rfind("<?xml", 0), 0u);
    EXPECT_NE(xml.find("</testsuite>\n"), std::string::npos) << "junit.xml is cut short";
  }
}

class CrashSafetyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) /
            ("crash_safety_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
             std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(root_);
  }
  fs::path root_;
};

TEST_F(CrashSafetyTest, KilledDatasetResumesToTheUninterruptedDataset) {
  const std::vector<std::string> common = {"dataset", "--count", "30", "--threads", "2"};
  auto with_out = [&](const fs::path& out) {
    std::vector<std::string> args = common;
    args.insert(args.end(), {"--out", out.string()});
    return args;
  };
  const fs::path log = root_ / "log.txt";
  const Outcome reference = RunAndKill(with_out(root_ / "reference"), -1, log);
  ASSERT_EQ(reference.exit_code, 0) << ReadText(log);

  std::uint64_t seed = 7;
  const fs::path out = root_ / "killed";
  int kills = 0;
  for (int attempt = 0; attempt < kKills; ++attempt) {
    // Anywhere from start-up to the end of the run.
    const double after = 0.02 + UniformFromSeed(&seed) * reference.seconds;
    const Outcome outcome = RunAndKill(with_out(out), after, log);
    if (!outcome.killed) {
      ASSERT_EQ(outcome.exit_code, 0) << ReadText(log);
      break;
    }
    ++kills;
    SCOPED_TRACE("after kill " + std::to_string(kills) + " at " + std::to_string(after) + " s");
    ExpectDatasetConsistent(out);
  }
  // Resumed to the end; then the same files, byte for byte.
  ASSERT_EQ(RunAndKill(with_out(out), -1, log).exit_code, 0) << ReadText(log);
  std::printf("dataset killed %d times\n", kills);
  ExpectDatasetConsistent(out);
  // A shard manifest lists items in the order the workers finished them, which two
  // threads do not fix even without kills: compared as sets of lines.
  std::map<std::string, std::string> resumed = VisibleFiles(out);
  std::map<std::string, std::string> uninterrupted = VisibleFiles(root_ / "reference");
  for (auto* files : {&resumed, &uninterrupted}) {
    for (auto& [name, bytes] : *files) {
      if (fs::path(name).parent_path() == "manifest") bytes = SortedLines(bytes);
    }
  }
  EXPECT_EQ(resumed, uninterrupted);
  EXPECT_EQ(HiddenEntries(out), 0) << "temporary files of killed runs left behind";
  EXPECT_EQ(
      RunAndKill({"dataset", "--finalize", "--verify", "--out", out.string()}, -1, log).exit_code,
      0)
      << ReadText(log);
}

TEST_F(CrashSafetyTest, KilledSuiteLeavesReportsAbsentOrWhole) {
  // Two short scenarios of the depth-only tracker (no forest needed).
  const fs::path scenarios = root_ / "scenarios";
  fs::create_directories(scenarios);
  for (const char* name : {"crash_a", "crash_b"}) {
    std::ofstream(scenarios / (std::string(name) + ".yaml"))
        << "name: " << name << "\nduration_s: 0.3\ntracker: {mode: depth_only}\n"
        << "motion:\n  keyframes:\n    - {t: 0, pose: open, position_mm: [0, 60, 400]}\n"
        << "    - {t: 0.3, pose: relaxed}\n";
  }
  const fs::path log = root_ / "log.txt";
  auto suite = [&](const fs::path& report, const fs::path& junit) {
    return std::vector<std::string>{"suite",         scenarios.string(), "--report",
                                    report.string(), "--junit",          junit.string()};
  };
  const Outcome reference =
      RunAndKill(suite(root_ / "reference", root_ / "reference.xml"), -1, log);
  ASSERT_EQ(reference.exit_code, 0) << ReadText(log);

  std::uint64_t seed = 11;
  const fs::path report = root_ / "report";
  const fs::path junit = root_ / "junit.xml";
  int kills = 0;
  for (int attempt = 0; attempt < kKills && !fs::exists(report); ++attempt) {
    const double after = 0.02 + UniformFromSeed(&seed) * reference.seconds;
    const Outcome outcome = RunAndKill(suite(report, junit), after, log);
    kills += outcome.killed;
    SCOPED_TRACE("kill at " + std::to_string(after) + " s");
    ExpectReportAbsentOrWhole(report, junit);
  }
  if (!fs::exists(report)) {
    ASSERT_EQ(RunAndKill(suite(report, junit), -1, log).exit_code, 0) << ReadText(log);
  }
  std::printf("suite killed %d times\n", kills);
  ExpectReportAbsentOrWhole(report, junit);
  // The same results as the uninterrupted run (timings aside).
  const json a = json::parse(ReadText(report / "report.json"));
  const json b = json::parse(ReadText(root_ / "reference" / "report.json"));
  ASSERT_EQ(a.at("scenarios").size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(a["scenarios"][i]["metrics"]["output_hash"],
              b["scenarios"][i]["metrics"]["output_hash"]);
  }
  // Staging directories of killed runs are cleaned up by the next run.
  int stale = 0;
  for (const auto& entry : fs::directory_iterator(root_)) {
    stale += entry.path().filename().string().rfind(".report.partial-", 0) == 0;
  }
  EXPECT_EQ(stale, 0) << "staging directories of killed runs left behind";
}

}  // namespace
}  // namespace handloop::cli::testing

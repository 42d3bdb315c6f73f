// Test helpers: run the handloop program and read what it wrote.
#ifndef HANDLOOP_TESTS_TOOLS_CLI_CLI_RUNNER_H_
#define HANDLOOP_TESTS_TOOLS_CLI_CLI_RUNNER_H_

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace handloop::cli::testing {

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs the program with its output in a file named after the calling test (ctest
// runs tests in parallel).
inline CliResult RunHandloop(const std::string& arguments) {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string log =
      ::testing::TempDir() + "/handloop_" + test->test_suite_name() + "_" + test->name() + ".txt";
  const std::string command = std::string(HANDLOOP_CLI) + " " + arguments + " > " + log + " 2>&1";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadText(log)};
}

}  // namespace handloop::cli::testing

#endif  // HANDLOOP_TESTS_TOOLS_CLI_CLI_RUNNER_H_

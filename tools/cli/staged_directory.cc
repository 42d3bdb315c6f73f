#include "tools/cli/staged_directory.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <string>

#include "sim/input_error.h"

namespace handloop::cli {

namespace fs = std::filesystem;

namespace {

// The target as an absolute path naming the directory itself ("out/" and "out" are
// the same; "." is the current directory by name), or InputError for paths that name
// no replaceable directory, such as "/".
fs::path NormalizedTarget(const fs::path& target) {
  fs::path normalized = fs::absolute(target).lexically_normal();
  if (!normalized.has_filename()) normalized = normalized.parent_path();
  if (normalized == normalized.root_path() || normalized.filename() == "..") {
    throw sim::InputError("output '" + target.string() + "': not a directory that can be written");
  }
  return normalized;
}

// Removes staging directories of this target left by processes that no longer run
// (killed before they could commit or clean up): they are never complete outputs.
void RemoveStaleStaging(const fs::path& parent, const std::string& prefix) {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(parent, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid_text = name.substr(prefix.size());
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    const long pid = std::stol(pid_text);
    if (pid <= 0 || pid == getpid()) continue;
    if (kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or unknown
    std::error_code ignored;
    fs::remove_all(entry.path(), ignored);
  }
}

}  // namespace

StagedDirectory::StagedDirectory(const fs::path& target, bool overwrite)
    : target_(NormalizedTarget(target)) {
  std::error_code error;
  const bool exists = fs::exists(target_, error);
  if (exists && !fs::is_directory(target_, error)) {
    throw sim::InputError("output '" + target.string() + "' exists and is not a directory");
  }
  if (exists && !fs::is_empty(target_, error) && !overwrite) {
    throw sim::InputError("output '" + target.string() +
                          "' exists and is not empty (pass --overwrite to replace it)");
  }
  const fs::path parent = target_.parent_path();
  fs::create_directories(parent, error);
  if (error) {
    throw sim::InputError("output '" + target.string() + "': cannot create " + parent.string() +
                          ": " + error.message());
  }
  RemoveStaleStaging(parent, "." + target_.filename().string() + ".partial-");
  const std::string suffix = "-" + std::to_string(getpid());
  staging_ = parent / ("." + target_.filename().string() + ".partial" + suffix);
  backup_ = parent / ("." + target_.filename().string() + ".replaced" + suffix);
  fs::remove_all(staging_, error);
  fs::create_directory(staging_, error);
  if (error) {
    throw sim::InputError("output '" + target.string() + "': cannot create " + staging_.string() +
                          ": " + error.message());
  }
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
}

fs::path StagedDirectory::Subdirectory(const std::string& name) const {
  const fs::path directory = staging_ / name;
  std::error_code error;
  fs::create_directories(directory, error);
  if (error) {
    throw sim::InputError("output: cannot create " + directory.string() + ": " + error.message());
  }
  return directory;
}

void StagedDirectory::Commit() {
  // An existing target is moved aside first and deleted only once the new output
  // is in place; if the swap fails, it is put back.
  std::error_code error;
  const bool replacing = fs::exists(target_);
  if (replacing) {
    fs::remove_all(backup_, error);
    fs::rename(target_, backup_, error);
    if (error) {
      throw sim::InputError("output '" + target_.string() +
                            "': cannot move the old output aside: " + error.message());
    }
  }
  fs::rename(staging_, target_, error);
  if (error) {
    std::error_code ignored;
    if (replacing) fs::rename(backup_, target_, ignored);
    throw sim::InputError("output '" + target_.string() +
                          "': cannot move the finished output in place: " + error.message());
  }
  committed_ = true;
  if (replacing) fs::remove_all(backup_, error);
}

}  // namespace handloop::cli

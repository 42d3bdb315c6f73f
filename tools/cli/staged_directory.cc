#include "tools/cli/staged_directory.h"

#include <unistd.h>

#include "sim/input_error.h"

namespace handloop::cli {

namespace fs = std::filesystem;

StagedDirectory::StagedDirectory(const fs::path& target, bool overwrite) : target_(target) {
  std::error_code error;
  if (fs::exists(target_) && !(fs::is_directory(target_) && fs::is_empty(target_)) && !overwrite) {
    throw sim::InputError("output '" + target_.string() +
                          "' exists and is not empty (pass --overwrite to replace it)");
  }
  const fs::path parent = fs::absolute(target_).parent_path();
  fs::create_directories(parent, error);
  if (error) {
    throw sim::InputError("output '" + target_.string() + "': cannot create " + parent.string() +
                          ": " + error.message());
  }
  staging_ = parent / ("." + target_.filename().string() + ".partial-" + std::to_string(getpid()));
  fs::remove_all(staging_, error);
  fs::create_directory(staging_, error);
  if (error) {
    throw sim::InputError("output '" + target_.string() + "': cannot create " + staging_.string() +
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
  fs::create_directories(directory);
  return directory;
}

void StagedDirectory::Commit() {
  std::error_code error;
  if (fs::exists(target_)) fs::remove_all(target_, error);
  fs::rename(staging_, target_, error);
  if (error) {
    throw sim::InputError("output '" + target_.string() +
                          "': cannot move the finished output in place: " + error.message());
  }
  committed_ = true;
}

}  // namespace handloop::cli

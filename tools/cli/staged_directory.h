// An output directory that appears only when complete.
//
// Files are written into a hidden sibling staging directory; Commit renames it to the
// target. If the command fails (or the process dies) first, the target is untouched:
// no directory is ever left looking complete. The destructor removes an uncommitted
// staging directory.
#ifndef HANDLOOP_TOOLS_CLI_STAGED_DIRECTORY_H_
#define HANDLOOP_TOOLS_CLI_STAGED_DIRECTORY_H_

#include <filesystem>
#include <string>

namespace handloop::cli {

class StagedDirectory {
 public:
  // Throws sim::InputError if target exists and is not an empty directory (unless
  // overwrite, and then only if it is a directory), or cannot be created.
  StagedDirectory(const std::filesystem::path& target, bool overwrite);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  // Where to write; subdirectories are created on demand by Subdirectory.
  const std::filesystem::path& path() const { return staging_; }
  std::filesystem::path Subdirectory(const std::string& name) const;

  // Moves the staged files to the target (replacing it when overwriting).
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  std::filesystem::path backup_;  // where a replaced target waits until the swap is done
  bool committed_ = false;
};

}  // namespace handloop::cli

#endif  // HANDLOOP_TOOLS_CLI_STAGED_DIRECTORY_H_

#include "fuzz/fuzz_files.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>

namespace handloop::fuzz {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void Fail(const std::string& message) {
  std::fprintf(stderr, "fuzz harness: %s\n", message.c_str());
  std::abort();
}

// Removes the directory when the process exits normally (libFuzzer's -runs, -max_total_time).
struct Scratch {
  fs::path dir;
  Scratch() {
    dir = fs::temp_directory_path() / ("handloop-fuzz-" + std::to_string(getpid()));
    std::error_code error;
    fs::create_directories(dir, error);
    if (error) Fail("cannot create " + dir.string() + ": " + error.message());
  }
  ~Scratch() {
    std::error_code error;
    fs::remove_all(dir, error);
  }
};

}  // namespace

const fs::path& ScratchDirectory() {
  static const Scratch scratch;
  return scratch.dir;
}

fs::path WriteScratchFile(const std::string& relative_path, const std::uint8_t* data,
                          std::size_t size) {
  const fs::path path = ScratchDirectory() / relative_path;
  std::error_code error;
  fs::create_directories(path.parent_path(), error);
  if (error) Fail("cannot create " + path.parent_path().string() + ": " + error.message());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) Fail("cannot write " + path.string());
  return path;
}

void ClearScratchDirectory() {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(ScratchDirectory(), error)) {
    fs::remove_all(entry.path(), error);
  }
}

fs::path SourceFile(const std::string& relative_path) {
  return fs::path(HANDLOOP_SOURCE_DIR) / relative_path;
}

}  // namespace handloop::fuzz

// Whole-file text reading and writing for the report commands; errors are InputError.
#ifndef HANDLOOP_TOOLS_CLI_TEXT_FILES_H_
#define HANDLOOP_TOOLS_CLI_TEXT_FILES_H_

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "sim/input_error.h"

namespace handloop::cli {

inline void WriteTextFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw sim::InputError("cannot write " + path.string());
}

// Writes a sibling temporary file and renames it over path: readers never see half a file.
inline void WriteTextFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path partial =
      path.parent_path() /
      ("." + path.filename().string() + ".partial-" + std::to_string(getpid()));
  WriteTextFile(partial, text);
  std::error_code error;
  std::filesystem::rename(partial, path, error);
  if (error) {
    std::filesystem::remove(partial, error);
    throw sim::InputError("cannot write " + path.string());
  }
}

inline std::string ReadTextFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw sim::InputError("cannot read " + path.string());
  std::string text(std::istreambuf_iterator<char>(in), {});
  if (in.bad()) throw sim::InputError("cannot read " + path.string());
  return text;
}

}  // namespace handloop::cli

#endif  // HANDLOOP_TOOLS_CLI_TEXT_FILES_H_

// Scratch files for fuzz targets whose reader takes a path.
//
// Each process writes into its own directory under the system's temporary folder, so
// two targets (or two jobs of one target) never share a file; it is removed at exit.
#ifndef HANDLOOP_FUZZ_FUZZ_FILES_H_
#define HANDLOOP_FUZZ_FUZZ_FILES_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace handloop::fuzz {

// This process's scratch directory (created on first use).
const std::filesystem::path& ScratchDirectory();

// Writes `size` bytes to ScratchDirectory() / relative_path (folders created) and
// returns the full path. Aborts if it cannot: a broken harness is not a finding.
std::filesystem::path WriteScratchFile(const std::string& relative_path, const std::uint8_t* data,
                                       std::size_t size);

// Empties the scratch directory, so one input's files never leak into the next.
void ClearScratchDirectory();

// A file of the repository (HANDLOOP_SOURCE_DIR / relative_path).
std::filesystem::path SourceFile(const std::string& relative_path);

}  // namespace handloop::fuzz

#endif  // HANDLOOP_FUZZ_FUZZ_FILES_H_

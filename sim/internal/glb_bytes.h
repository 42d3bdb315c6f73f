// Byte-level fix-up of glTF 2.0 binary files written by assimp (internal to rig_io).
#ifndef HANDLOOP_SIM_INTERNAL_GLB_BYTES_H_
#define HANDLOOP_SIM_INTERNAL_GLB_BYTES_H_

#include <cstddef>
#include <optional>
#include <string>

namespace handloop::sim::internal {

// Where a GLB's chunks are: the JSON chunk, then the BIN chunk if there is one.
struct GlbLayout {
  size_t json_start = 0, json_length = 0;
  bool has_bin = false;
  size_t bin_start = 0, bin_length = 0;
};
// nullopt unless `glb` has the glTF header and a JSON chunk first, and every chunk it
// declares lies within the bytes.
std::optional<GlbLayout> FindGlbChunks(const std::string& glb);

// assimp 5.2's glTF exporter leaves gaps in the binary buffer that no buffer view
// covers, filled with whatever memory held: the same mesh then gives different files.
// Zeroes every byte of the BIN chunk outside all buffer views, so the file is a pure
// function of the scene. Leaves `glb` unchanged if it is not a well-formed GLB with a
// JSON and a BIN chunk. Returns the number of bytes zeroed.
size_t ZeroUnreferencedGlbBytes(std::string* glb);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_GLB_BYTES_H_

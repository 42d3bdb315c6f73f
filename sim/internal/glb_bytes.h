// Byte-level fix-up of glTF 2.0 binary files written by assimp (internal to rig_io).
#ifndef HANDLOOP_SIM_INTERNAL_GLB_BYTES_H_
#define HANDLOOP_SIM_INTERNAL_GLB_BYTES_H_

#include <string>

namespace handloop::sim::internal {

// assimp 5.2's glTF exporter leaves gaps in the binary buffer that no buffer view
// covers, filled with whatever memory held: the same mesh then gives different files.
// Zeroes every byte of the BIN chunk outside all buffer views, so the file is a pure
// function of the scene. Leaves `glb` unchanged if it is not a well-formed GLB with a
// JSON and a BIN chunk. Returns the number of bytes zeroed.
size_t ZeroUnreferencedGlbBytes(std::string* glb);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_GLB_BYTES_H_

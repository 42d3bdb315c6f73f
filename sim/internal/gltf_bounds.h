// Bounds of a glTF 2.0 file's binary data, checked before assimp reads it (internal to
// rig_io). Debian's assimp 5.2 trusts some of them: an accessor whose byteOffset runs
// past its bufferView made it copy beyond its buffer (heap-buffer-overflow); a skin
// without inverseBindMatrices and out-of-range indices of a line loop made it read
// through a null pointer (all found by fuzz/mesh_fuzzer).
#ifndef HANDLOOP_SIM_INTERNAL_GLTF_BOUNDS_H_
#define HANDLOOP_SIM_INTERNAL_GLTF_BOUNDS_H_

#include <filesystem>
#include <string>

namespace handloop::sim::internal {

// For a .glb or .gltf file: throws InputError "WHERE: ..." naming the first accessor,
// buffer view or buffer whose bytes lie outside what holds them (accessor in its view,
// sparse indices and values in theirs, view in its buffer, buffer in the GLB's BIN
// chunk, a data: URI or an external file), or a skin without one float MAT4 inverse
// bind matrix per joint, or a primitive index beyond its vertices; also JSON that does
// not parse as strict UTF-8 JSON and base64 that is not valid. Other
// extensions are left to assimp, which refuses bad files with its own message.
void CheckGltfBounds(const std::filesystem::path& file, const std::string& where);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_GLTF_BOUNDS_H_

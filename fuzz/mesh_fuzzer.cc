// Rigged meshes read through assimp and mapped to our joints (sim/rig_io.h). The first
// byte picks the file extension, which is how assimp chooses its importer.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_files.h"
#include "sim/input_error.h"
#include "sim/rig_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kExtensions[] = {".glb", ".gltf", ".dae", ".fbx"};
  const std::string name = std::string("mesh") + kExtensions[data[0] % 4];
  handloop::fuzz::ClearScratchDirectory();
  const std::string file = handloop::fuzz::WriteScratchFile(name, data + 1, size - 1).string();
  try {
    handloop::sim::LoadHandRig(file);
  } catch (const handloop::sim::InputError&) {
  }
  return 0;
}

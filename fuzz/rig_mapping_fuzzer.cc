// Joint mapping files of imported meshes (sim/rig_io.h, RigLoadOptions::joint_map_file),
// applied to a committed mesh.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_files.h"
#include "sim/input_error.h"
#include "sim/rig_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  handloop::sim::RigLoadOptions options;
  options.joint_map_file = handloop::fuzz::WriteScratchFile("joints.yaml", data, size).string();
  try {
    handloop::sim::LoadHandRig(handloop::fuzz::SourceFile("meshes/hand_right.glb").string(),
                               options);
  } catch (const handloop::sim::InputError&) {
  }
  return 0;
}

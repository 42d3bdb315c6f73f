// Scenario files (sim/scenario.h): the YAML parser, the motion parser and, for a
// scenario naming a mesh file, the rig it asks for (sim/scenario_rig.h).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_files.h"
#include "sim/input_error.h"
#include "sim/scenario.h"
#include "sim/scenario_rig.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // Relative paths (mesh, sensor profile file) resolve against scenarios/, so the
    // seeds' references to the committed meshes and profiles stay valid.
    const handloop::sim::Scenario scenario =
        handloop::sim::ParseScenario(text, handloop::fuzz::SourceFile("scenarios/fuzz.yaml"));
    scenario.FrameCount();
    // The default hand is generated (a second of meshing, no outside data), and a path
    // may name any file of the machine (mesh_fuzzer covers meshes): only a committed
    // mesh is loaded.
    const std::string mesh = scenario.hand.mesh_file.lexically_normal().string();
    if (mesh.rfind(handloop::fuzz::SourceFile("meshes/").string(), 0) == 0) {
      handloop::sim::BuildScenarioRig(scenario.hand);
    }
  } catch (const handloop::sim::InputError&) {
    // Bad input, reported as such: not a finding.
  }
  return 0;
}

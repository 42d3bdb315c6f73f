#include "sim/scenario_rig.h"

#include "sim/mesh_generator.h"
#include "sim/rig_io.h"

namespace handloop::sim {

HandRig BuildScenarioRig(const ScenarioHand& hand) {
  if (hand.mesh_file.empty()) return BuildRig(GenerateHandMesh(hand.shape, hand.side), hand.side);
  RigLoadOptions options;
  options.side = hand.side;
  return LoadHandRig(hand.mesh_file.string(), options);
}

}  // namespace handloop::sim

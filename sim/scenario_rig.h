// The hand rig a scenario asks for (`hand` in scenarios/README.md).
#ifndef HANDLOOP_SIM_SCENARIO_RIG_H_
#define HANDLOOP_SIM_SCENARIO_RIG_H_

#include "sim/hand_rig.h"
#include "sim/scenario.h"

namespace handloop::sim {

// `mesh: default` generates the parametric hand of hand.shape (sim/mesh_generator.h,
// about a second for the default 10k triangles); a mesh file is loaded through
// sim/rig_io.h as the given side. Nothing is cached: callers that run one hand many
// times keep the rig. Throws InputError naming the mesh for a file that cannot be read.
HandRig BuildScenarioRig(const ScenarioHand& hand);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_SCENARIO_RIG_H_

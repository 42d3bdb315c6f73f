// The hand rig a scenario asks for (`hand` in scenarios/README.md).
#ifndef HANDLOOP_SIM_SCENARIO_RIG_H_
#define HANDLOOP_SIM_SCENARIO_RIG_H_

#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "sim/hand_rig.h"
#include "sim/scenario.h"

namespace handloop::sim {

// `mesh: default` generates the parametric hand of hand.shape (sim/mesh_generator.h,
// about a second for the default 10k triangles); a mesh file is loaded through
// sim/rig_io.h as the given side. Nothing is cached here (ScenarioRigCache below
// shares rigs). Throws InputError naming the mesh for a file that cannot be read.
HandRig BuildScenarioRig(const ScenarioHand& hand);

// Rigs shared by the scenarios of a suite that ask for the same hand (the same mesh
// file or shape keys, and side), each built once: most of the library uses the
// default hand, and a rig is plain data, safe to read from many threads.
// Thread-safe; a hand that fails to build throws for every caller asking for it.
class ScenarioRigCache {
 public:
  std::shared_ptr<const HandRig> Get(const ScenarioHand& hand);

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_future<std::shared_ptr<const HandRig>>> rigs_;
};

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_SCENARIO_RIG_H_

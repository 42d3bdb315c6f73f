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

std::shared_ptr<const HandRig> ScenarioRigCache::Get(const ScenarioHand& hand) {
  // What decides the rig: the file, or the shape as written, and the side.
  std::string key = (hand.side == Side::kLeft ? "left|" : "right|") + hand.mesh_file.string();
  for (const std::string& shape : hand.shape_keys) key += "|" + shape;
  std::promise<std::shared_ptr<const HandRig>> promise;
  std::shared_future<std::shared_ptr<const HandRig>> rig;
  bool build = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto found = rigs_.find(key);
    if (found != rigs_.end()) {
      rig = found->second;
    } else {
      rig = promise.get_future().share();
      rigs_.emplace(key, rig);
      build = true;
    }
  }
  if (build) {
    // Built outside the lock: other hands build meanwhile; callers of this one wait.
    try {
      promise.set_value(std::make_shared<const HandRig>(BuildScenarioRig(hand)));
    } catch (...) {
      promise.set_exception(std::current_exception());
    }
  }
  return rig.get();
}

}  // namespace handloop::sim

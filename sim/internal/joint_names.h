// Maps bone names of outside rigs to our joints (internal to the rig loader).
#ifndef HANDLOOP_SIM_INTERNAL_JOINT_NAMES_H_
#define HANDLOOP_SIM_INTERNAL_JOINT_NAMES_H_

#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "sim/hand_skeleton.h"

namespace handloop::sim::internal {

// A bone rigidly attached to the wrist that is not one of our joints (the OpenXR palm
// and finger metacarpal joints): its weights are given to the wrist.
inline constexpr int kRigidToWrist = -2;

// Lower case, with any "namespace:" or "armature|" prefix removed and '-', '.' and ' '
// turned into '_'.
std::string NormalizeBoneName(std::string_view name);

// Side named by a bone or node name: a "left"/"right" word or an l/r prefix or suffix.
std::optional<Side> SideFromName(std::string_view name);

// Our joint (or kRigidToWrist) for a bone name: our names, WebXR and OpenXR names, with
// or without a side prefix or suffix. nullopt if unknown.
std::optional<int> BuiltInJointForBone(std::string_view bone_name);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_JOINT_NAMES_H_

// Reading and writing skinned hand meshes through assimp.
//
// LoadHandRig reads any skinned hand assimp can read (glTF 2.0, FBX, Collada, ...).
// Joints are mapped by name, never by the node tree (some assets keep every joint
// flat under one node): our names (hand_skeleton.h), the WebXR / OpenXR hand-joint
// names (`wrist`, `thumb-metacarpal`, `index-finger-phalanx-proximal`, ...,
// `pinky-finger-tip`, or the OpenXR enum style `index_proximal`, `little_tip`), or a
// YAML mapping file. A bone's bind-pose position comes from its inverse bind matrix.
#ifndef HANDLOOP_SIM_RIG_IO_H_
#define HANDLOOP_SIM_RIG_IO_H_

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "sim/hand_mesh.h"
#include "sim/hand_rig.h"

namespace handloop::sim {

struct RigLoadOptions {
  // Which hand; unset = the mapping file's `side`, else a `left`/`right` hint in the
  // node or bone names, else right.
  std::optional<Side> side;
  // Millimetres per file unit; unset = the mapping file's `units`, else detected
  // from the hand's size (metres, centimetres or millimetres).
  std::optional<double> millimetres_per_unit;
  // Optional YAML file:
  //   side: left            # optional
  //   units: m              # optional: m, cm or mm
  //   joints:               # file bone name -> our joint name, or "palm" for a bone
  //     Hand_L: wrist       # rigidly attached to the wrist (palm, finger metacarpals)
  //     Index1_L: index_mcp
  // Bones listed here are mapped first; the rest by the built-in names.
  std::string joint_map_file;
};

// What LoadHandRig found, for messages and tests.
struct RigLoadReport {
  double millimetres_per_unit = 1.0;
  bool units_detected = false;
  std::vector<std::string> warnings;  // e.g. tip joints derived from vertices
};

// Bones that map to no joint are ignored (with a warning) if they carry no weight.
// Throws InputError naming the file and the problem: missing or unreadable file, no
// mesh, no skin, a weighted bone that maps to no joint, two bones for one joint,
// missing required joints, vertices without weights, undetectable units.
HandRig LoadHandRig(const std::string& path, const RigLoadOptions& options = {},
                    RigLoadReport* report = nullptr);

struct RigSaveOptions {
  std::string format = "glb2";           // assimp exporter id: glb2, gltf2, collada, fbx, ...
  double millimetres_per_unit = 1000.0;  // glTF is in metres
  bool flat_hierarchy = false;           // every joint a child of one node, as some assets do
  bool tip_bones = true;                 // write the tip joints (as bones without weights)
  // Bone name of each joint; empty entries take our names (hand_skeleton.h).
  std::array<std::string, kNumJoints> bone_names;
};

// Writes a skinned mesh (millimetres) with a skin of our joints, the hierarchy of
// hand_skeleton.h (unless flat) and the side in the root node's name. Written to a
// temporary file and renamed: never half-written. Throws InputError if it cannot be
// written.
void SaveHandMesh(const HandMesh& mesh, Side side, const std::string& path,
                  const RigSaveOptions& options = {});

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_RIG_IO_H_

// Procedural, parametric, watertight hand mesh with a forearm stub, skinned to the
// anatomical skeleton of hand_skeleton.h.
//
// The surface is the zero isosurface of a smooth signed-distance blend of capsules
// (phalanges, forearm) and a rounded palm, extracted with VTK's flying edges and
// simplified to a triangle count by quadric edge collapse (mesh_simplifier.h). Skin
// weights blend only along the skeleton chain (a vertex of the index finger is never
// weighted to the middle finger), at most four influences per vertex.
//
// Mesh frame (the canonical hand frame): origin at the wrist joint, fingers along -y,
// palm facing -z, thumb on +x for a right hand and on -x for a left hand. Millimetres.
// The generator is deterministic: the same shape gives a bitwise-identical mesh.
#ifndef HANDLOOP_SIM_MESH_GENERATOR_H_
#define HANDLOOP_SIM_MESH_GENERATOR_H_

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "sim/hand_mesh.h"
#include "sim/hand_skeleton.h"

namespace handloop::sim {

struct HandShape {
  double length_mm = 185.0;       // wrist joint to middle fingertip
  double palm_width_mm = 85.0;    // across the index and pinky MCP knuckles, surface to surface
  double finger_thickness = 1.0;  // scale of every finger and thumb radius
  // Scale of each finger's length (thumb, index, middle, ring, pinky) relative to the
  // average-adult proportions; the middle ratio also scales with length_mm.
  std::array<double, kNumFingers> finger_length_ratio{1.0, 1.0, 1.0, 1.0, 1.0};
  double forearm_length_mm = 70.0;  // stub beyond the wrist joint
  // Isosurface grid spacing: the accuracy of the surface that is then simplified, and
  // the main cost of generating it. It does not set the triangle count. The grid is
  // made finer where it must be, never coarser: to half the thinnest finger radius, so
  // no fingertip is lost, and until the isosurface has more triangles than asked for.
  double voxel_mm = 2.4;
  // Triangle count of the mesh: the simplifier stops at this many, or one fewer for an
  // odd count (each edge collapse removes two). The renderer's cost grows with it.
  int triangles = 10000;
};

// Sets one shape key ("length_mm", "palm_width_mm", "finger_thickness",
// "thumb_length_ratio", "index_length_ratio", ..., "pinky_length_ratio",
// "forearm_length_mm", "voxel_mm", "triangles") from text. Throws InputError naming the
// key for an unknown key, a value that is not a number (not an integer, for
// "triangles"), or a value outside the documented range.
void SetShapeKey(std::string_view key, std::string_view value, HandShape* shape);

// The valid keys with their ranges, one line each, for --help texts.
std::string ShapeKeysHelp();

// Builds the mesh: joints (with tips at the fingertip surface), vertices, triangles,
// skin. Throws InputError if the shape is outside its ranges.
HandMesh GenerateHandMesh(const HandShape& shape, Side side);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_MESH_GENERATOR_H_

// A hand mesh bound to the anatomical skeleton, with joint axes derived from geometry.
//
// BuildRig takes a skinned mesh in any frame (a generated one, or one loaded from a
// file) and expresses it in the canonical hand frame: origin at the wrist joint, y from
// the middle MCP toward the wrist (fingers along -y), z opposite to the direction the
// palm faces, x = y cross z. Flexion and abduction axes of every joint come from the
// bone directions and the palm plane, so the same HandPose drives any mesh the same way.
#ifndef HANDLOOP_SIM_HAND_RIG_H_
#define HANDLOOP_SIM_HAND_RIG_H_

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "sim/hand_mesh.h"
#include "sim/hand_skeleton.h"

namespace handloop::sim {

struct HandRig {
  Side side = Side::kRight;
  HandMesh mesh;                      // bind pose, hand frame, millimetres
  std::vector<std::uint8_t> labels;   // part label of each vertex
  Eigen::Isometry3d hand_from_input;  // the frame change BuildRig applied
  // Unit axes in the hand frame at rest; a positive angle rotates the child bone by
  // the right-hand rule about the axis. Zero vectors for joints without that DOF.
  std::array<Eigen::Vector3d, kNumJoints> flexion_axis;
  std::array<Eigen::Vector3d, kNumJoints> abduction_axis;
};

// Builds the rig. Throws InputError if the joints are degenerate (coincident joints,
// a palm without width) or the skin refers to joints out of range.
HandRig BuildRig(HandMesh mesh, Side side);

// Wrist to middle fingertip distance of the bind pose, mm.
double HandLength(const HandMesh& mesh);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_HAND_RIG_H_

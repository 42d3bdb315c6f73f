// A skinned triangle mesh of a hand in its bind pose.
#ifndef HANDLOOP_SIM_HAND_MESH_H_
#define HANDLOOP_SIM_HAND_MESH_H_

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "sim/hand_skeleton.h"

namespace handloop::sim {

// Up to four joint influences of one vertex. Unused slots have weight 0 and joint 0;
// used weights are positive, sorted in decreasing order, and sum to 1.
struct SkinInfluences {
  std::array<std::int32_t, 4> joints{0, 0, 0, 0};
  std::array<float, 4> weights{0.f, 0.f, 0.f, 0.f};
};

// Bind-pose geometry in millimetres, in the mesh's own frame. Triangles are wound
// counter-clockwise seen from outside (outward normals by the right-hand rule).
struct HandMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<SkinInfluences> skin;  // one per vertex
  // Bind-pose position of every joint, millimetres, same frame as vertices.
  std::array<Eigen::Vector3d, kNumJoints> joints;
};

// Part label of each vertex: the part of its dominant joint (JointPart).
std::vector<std::uint8_t> VertexPartLabels(const HandMesh& mesh);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_HAND_MESH_H_

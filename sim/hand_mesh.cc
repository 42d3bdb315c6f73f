#include "sim/hand_mesh.h"

namespace handloop::sim {

std::vector<std::uint8_t> VertexPartLabels(const HandMesh& mesh) {
  std::vector<std::uint8_t> labels(mesh.skin.size());
  for (size_t i = 0; i < mesh.skin.size(); ++i) {
    // Influences are sorted by decreasing weight, so slot 0 is the dominant joint.
    labels[i] = JointPart(mesh.skin[i].joints[0]);
  }
  return labels;
}

}  // namespace handloop::sim

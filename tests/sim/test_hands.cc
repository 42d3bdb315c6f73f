#include "tests/sim/test_hands.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>

#include "sim/mesh_generator.h"

namespace handloop::sim::testing {
namespace {

// Adds a box around the segment from a to b (half width across, half depth in z),
// rigidly weighted to joint.
void AddBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double half_width,
            double half_depth, int joint, HandMesh* mesh) {
  // Boxes stop short of the joints: exporters merge coincident vertices.
  const Eigen::Vector3d along = (b - a).normalized();
  const Eigen::Vector3d start = a + 0.5 * along;
  const Eigen::Vector3d stop = b - 0.5 * along;
  const Eigen::Vector3d depth = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d side = along.cross(depth).normalized();
  const int base = static_cast<int>(mesh->vertices.size());
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d end = (corner & 1) ? stop : start;
    const double s = (corner & 2) ? half_width : -half_width;
    const double d = (corner & 4) ? half_depth : -half_depth;
    mesh->vertices.push_back((end + s * side + d * depth).cast<float>());
    SkinInfluences influences;
    influences.joints[0] = joint;
    influences.weights[0] = 1.f;
    mesh->skin.push_back(influences);
  }
  // Quads of the box as corner indices (bit 0 = end, bit 1 = side, bit 2 = depth).
  const int quads[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& quad : quads) {
    mesh->triangles.emplace_back(base + quad[0], base + quad[1], base + quad[2]);
    mesh->triangles.emplace_back(base + quad[0], base + quad[2], base + quad[3]);
  }
}

}  // namespace

HandMesh MakeBoxHand() {
  HandMesh mesh;
  auto& j = mesh.joints;
  j[kForearm] = {0, 70, 0};
  j[kWrist] = {0, 0, 0};
  j[kThumbCmc] = {20, -20, -5};
  j[kThumbMcp] = {42, -48, -10};
  j[kThumbIp] = {56, -76, -12};
  j[kThumbTip] = {64, -100, -12};
  const double mcp_x[4] = {22, 0, -19, -36};
  const double mcp_y[4] = {-92, -95, -90, -82};
  const double lengths[4][3] = {{44, 26, 22}, {48, 30, 24}, {45, 28, 23}, {36, 22, 20}};
  for (int finger = kIndex; finger <= kPinky; ++finger) {
    const int mcp = FingerFirstJoint(finger);
    j[mcp] = {mcp_x[finger - 1], mcp_y[finger - 1], 0};
    for (int k = 1; k <= 3; ++k)
      j[mcp + k] = j[mcp + k - 1] - Eigen::Vector3d(0, lengths[finger - 1][k - 1], 0);
  }
  AddBox(j[kForearm], j[kWrist], 28, 20, kForearm, &mesh);
  AddBox(j[kWrist], j[kMiddleMcp], 40, 14, kWrist, &mesh);
  for (int joint = kThumbCmc; joint < kNumJoints; ++joint) {
    if (IsTipJoint(joint)) continue;
    AddBox(j[joint], j[JointChild(joint)], 7, 7, joint, &mesh);
  }
  return mesh;
}

const HandRig& BoxRig() {
  static const HandRig rig = BuildRig(MakeBoxHand(), Side::kRight);
  return rig;
}

const HandRig& DefaultRig(Side side) {
  static const HandRig right = BuildRig(GenerateHandMesh(HandShape(), Side::kRight), Side::kRight);
  static const HandRig left = BuildRig(GenerateHandMesh(HandShape(), Side::kLeft), Side::kLeft);
  return side == Side::kRight ? right : left;
}

std::string FreshTempDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("handloop_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace handloop::sim::testing

// Test meshes, reference depths and renderer set-up shared by the depth renderer's
// tests (tests/sim/render_test.cc and tests/sim/internal/): header-only, as the test
// build lists test sources by glob.
#ifndef HANDLOOP_TESTS_SIM_RENDER_TEST_SCENES_H_
#define HANDLOOP_TESTS_SIM_RENDER_TEST_SCENES_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "sim/camera.h"
#include "sim/render.h"

namespace handloop::sim::testing {

inline constexpr double kDepthTolerance = 0.05;  // mm
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct TestMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<std::uint8_t> labels;  // per vertex; empty = unlabelled
};

// A geodesic sphere: every icosahedron face cut into frequency^2 triangles, vertices
// pushed onto the sphere. Shared edge vertices are found by their exact barycentric
// key, so the mesh is watertight. 20 frequency^2 triangles, wound outward.
inline TestMesh Icosphere(int frequency, double radius, const Eigen::Vector3d& center) {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  const std::array<Eigen::Vector3d, 12> corners = {Eigen::Vector3d(-1, phi, 0),
                                                   {1, phi, 0},
                                                   {-1, -phi, 0},
                                                   {1, -phi, 0},
                                                   {0, -1, phi},
                                                   {0, 1, phi},
                                                   {0, -1, -phi},
                                                   {0, 1, -phi},
                                                   {phi, 0, -1},
                                                   {phi, 0, 1},
                                                   {-phi, 0, -1},
                                                   {-phi, 0, 1}};
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  TestMesh mesh;
  std::map<std::array<int, 6>, int> index_of;  // (corner, weight) pairs sorted by corner
  const auto vertex = [&](const int face[3], int i, int j) {
    std::array<std::pair<int, int>, 3> terms = {
        {{face[0], frequency - i - j}, {face[1], i}, {face[2], j}}};
    std::sort(terms.begin(), terms.end());
    std::array<int, 6> key;
    key.fill(-1);
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    int slot = 0;
    for (const auto& [corner, weight] : terms) {
      if (weight == 0) continue;
      key[slot++] = corner;
      key[slot++] = weight;
      point += weight * corners[corner];
    }
    const auto [it, inserted] = index_of.emplace(key, static_cast<int>(mesh.vertices.size()));
    if (inserted) mesh.vertices.push_back(center + radius * point.normalized());
    return it->second;
  };
  for (const auto& face : faces) {
    for (int i = 0; i < frequency; ++i) {
      for (int j = 0; i + j < frequency; ++j) {
        mesh.triangles.emplace_back(vertex(face, i, j), vertex(face, i + 1, j),
                                    vertex(face, i, j + 1));
        if (i + j + 1 < frequency) {
          mesh.triangles.emplace_back(vertex(face, i + 1, j), vertex(face, i + 1, j + 1),
                                      vertex(face, i, j + 1));
        }
      }
    }
  }
  return mesh;
}

// A rectangle 2 half_width x 2 half_height in the plane through `center` with normal
// `normal`, as two triangles. Returns the in-plane axes through `axis_u`, `axis_v`.
inline TestMesh PlaneQuad(const Eigen::Vector3d& center, const Eigen::Vector3d& normal,
                          double half_width, double half_height, Eigen::Vector3d* axis_u,
                          Eigen::Vector3d* axis_v) {
  const Eigen::Vector3d n = normal.normalized();
  *axis_u = n.cross(Eigen::Vector3d::UnitY()).normalized();
  *axis_v = n.cross(*axis_u);
  TestMesh mesh;
  for (const auto& [su, sv] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    mesh.vertices.push_back(center + su * half_width * *axis_u + sv * half_height * *axis_v);
  }
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

inline void WriteVertices(const std::vector<Eigen::Vector3d>& vertices, DepthRenderer* renderer) {
  float* out = renderer->MutableVertices();
  for (size_t i = 0; i < vertices.size(); ++i) {
    for (int axis = 0; axis < 3; ++axis) out[3 * i + axis] = static_cast<float>(vertices[i][axis]);
  }
  renderer->CommitVertices();
}

inline std::unique_ptr<DepthRenderer> MakeRenderer(const CameraIntrinsics& intrinsics,
                                                   const TestMesh& mesh, int threads = 1) {
  auto renderer = std::make_unique<DepthRenderer>(
      intrinsics, mesh.triangles, static_cast<int>(mesh.vertices.size()), mesh.labels, threads);
  WriteVertices(mesh.vertices, renderer.get());
  return renderer;
}

inline constexpr RenderOutputs kAllOutputs{true, true, true, true};
// Every output, cosines included.
inline constexpr RenderOutputs kEveryOutput{true, true, true, true, true};

// Ray parameter (= z) of the first hit of the ray along `direction` with a sphere,
// by the geometric construction (not the renderer's quadratic); +inf on a miss.
// `gap` receives radius^2 minus the squared distance of the centre from the ray.
inline double SphereDepth(const Eigen::Vector3d& direction, const Eigen::Vector3d& center,
                          double radius, double* gap = nullptr) {
  const Eigen::Vector3d unit = direction.normalized();
  const double along = unit.dot(center);
  const double off_axis2 = center.squaredNorm() - along * along;
  const double remaining = radius * radius - off_axis2;
  if (gap) *gap = remaining;
  if (remaining < 0.0) return kInfinity;
  return (along - std::sqrt(remaining)) * unit.z();
}

// A plane tilted against the image, and the z depth at which a ray along `direction`
// meets it.
inline const Eigen::Vector3d kTiltedPlanePoint(10.0, -5.0, 600.0);
inline const Eigen::Vector3d kTiltedPlaneNormal = Eigen::Vector3d(0.25, -0.15, 1.0).normalized();

inline double PlaneDepth(const Eigen::Vector3d& direction) {
  return kTiltedPlaneNormal.dot(kTiltedPlanePoint) / kTiltedPlaneNormal.dot(direction);
}

// Same size, type and bytes, row by row (views included).
inline bool BitwiseEqual(const cv::Mat& a, const cv::Mat& b) {
  if (a.rows != b.rows || a.cols != b.cols || a.type() != b.type()) return false;
  const size_t row_bytes = a.cols * a.elemSize();
  for (int y = 0; y < a.rows; ++y) {
    if (std::memcmp(a.ptr(y), b.ptr(y), row_bytes) != 0) return false;
  }
  return true;
}

// The mesh moved, squashed and rippled: a deformation a refit has to follow.
inline std::vector<Eigen::Vector3d> Deformed(const TestMesh& mesh, const Eigen::Vector3d& center) {
  std::vector<Eigen::Vector3d> moved;
  for (const Eigen::Vector3d& p : mesh.vertices) {
    const Eigen::Vector3d local = p - center;
    const double ripple = 1.0 + 0.05 * std::sin(3.0 * std::atan2(local.y(), local.x()));
    moved.push_back(center + Eigen::Vector3d(25.0, -12.0, -30.0) +
                    ripple * Eigen::Vector3d(local.x() * 1.1, local.y() * 0.9, local.z()));
  }
  return moved;
}

// Two planes and three shapes, some overlapping MixedScene's sphere.
inline std::vector<Primitive> MixedPrimitives() {
  std::vector<Primitive> primitives(5);
  primitives[0].type = Primitive::Type::kPlane;
  primitives[0].center = {0.0, 0.0, 700.0};
  primitives[0].normal = {0.1, -0.2, 1.0};
  primitives[0].object_id = kObjectBackground;
  primitives[1].type = Primitive::Type::kBox;
  primitives[1].center = {-60.0, 40.0, 420.0};
  primitives[1].half_extents = {40.0, 30.0, 25.0};
  primitives[1].rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, 0.5).normalized()).toRotationMatrix();
  primitives[2].type = Primitive::Type::kCapsule;
  primitives[2].center = {-20.0, 30.0, 300.0};
  primitives[2].end = {40.0, 50.0, 390.0};
  primitives[2].radius = 12.0;
  primitives[2].object_id = kObjectOccluder + 1;
  primitives[3].center = {-90.0, -70.0, 400.0};
  primitives[3].radius = 25.0;
  primitives[3].object_id = kObjectOccluder + 2;
  primitives[4].type = Primitive::Type::kPlane;  // cuts through the first one
  primitives[4].center = {0.0, 0.0, 650.0};
  primitives[4].normal = {-0.4, 0.1, -1.0};
  primitives[4].object_id = kObjectBackground + 10;
  return primitives;
}

// A deformed icosphere among MixedPrimitives.
inline std::unique_ptr<DepthRenderer> MixedScene(const CameraIntrinsics& intrinsics, int threads) {
  const Eigen::Vector3d center(0.0, 0.0, 450.0);
  const TestMesh mesh = Icosphere(16, 60.0, center);
  auto renderer = MakeRenderer(intrinsics, mesh, threads);
  WriteVertices(Deformed(mesh, center), renderer.get());
  renderer->SetPrimitives(MixedPrimitives());
  return renderer;
}

}  // namespace handloop::sim::testing

#endif  // HANDLOOP_TESTS_SIM_RENDER_TEST_SCENES_H_

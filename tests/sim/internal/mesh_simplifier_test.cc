#include "sim/internal/mesh_simplifier.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "tests/sim/mesh_test_geometry.h"

namespace handloop::sim::internal {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------
// Closed meshes with a known surface, outward winding, millimetres.

// An icosahedron subdivided `levels` times (20 * 4^levels triangles), on a sphere.
TriangleMesh Icosphere(int levels, double radius) {
  const double golden = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> points = {{-1, golden, 0},  {1, golden, 0},   {-1, -golden, 0},
                                         {1, -golden, 0},  {0, -1, golden},  {0, 1, golden},
                                         {0, -1, -golden}, {0, 1, -golden},  {golden, 0, -1},
                                         {golden, 0, 1},   {-golden, 0, -1}, {-golden, 0, 1}};
  std::vector<Eigen::Vector3i> triangles = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoints;
    const auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto [it, inserted] = midpoints.try_emplace(key, static_cast<int>(points.size()));
      if (inserted) points.push_back(0.5 * (points[a] + points[b]));
      return it->second;
    };
    std::vector<Eigen::Vector3i> finer;
    for (const Eigen::Vector3i& t : triangles) {
      const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      finer.insert(finer.end(), {{t[0], ab, ca}, {t[1], bc, ab}, {t[2], ca, bc}, {ab, bc, ca}});
    }
    triangles = std::move(finer);
  }
  TriangleMesh mesh;
  for (const Eigen::Vector3d& point : points) {
    mesh.vertices.push_back((radius * point.normalized()).cast<float>());
  }
  mesh.triangles = std::move(triangles);
  return mesh;
}

// A torus around z: major radius R, tube radius r, on a grid of around x across cells.
TriangleMesh Torus(double major_radius, double tube_radius, int around, int across) {
  TriangleMesh mesh;
  for (int i = 0; i < around; ++i) {
    const double u = 2.0 * kPi * i / around;
    for (int j = 0; j < across; ++j) {
      const double v = 2.0 * kPi * j / across;
      const double distance_from_axis = major_radius + tube_radius * std::cos(v);
      mesh.vertices.push_back(Eigen::Vector3d(distance_from_axis * std::cos(u),
                                              distance_from_axis * std::sin(u),
                                              tube_radius * std::sin(v))
                                  .cast<float>());
    }
  }
  const auto index = [&](int i, int j) { return (i % around) * across + (j % across); };
  for (int i = 0; i < around; ++i) {
    for (int j = 0; j < across; ++j) {
      // Counter-clockwise in (u, v): d/du x d/dv points out of the tube.
      mesh.triangles.emplace_back(index(i, j), index(i + 1, j), index(i, j + 1));
      mesh.triangles.emplace_back(index(i + 1, j), index(i + 1, j + 1), index(i, j + 1));
    }
  }
  return mesh;
}

// A fixed pseudo-random number in [-0.5, 0.5) for each integer (a hash, so no
// generator state and no implementation-defined distribution).
double Jitter(unsigned int key) {
  key ^= key >> 16;
  key *= 0x7feb352du;
  key ^= key >> 15;
  key *= 0x846ca68bu;
  key ^= key >> 16;
  return key / 4294967296.0 - 0.5;
}

// The surface of the box [-size/2, size/2], each face a grid of n x n cells. With
// jitter, the vertices inside a face move within it by up to jitter cells, which makes
// the triangles irregular but keeps the faces flat.
TriangleMesh TessellatedBox(const Eigen::Vector3d& size, int n, double jitter = 0.0) {
  TriangleMesh mesh;
  std::map<std::array<int, 3>, int> index_of;
  const auto vertex = [&](const std::array<int, 3>& grid_point) {
    const auto [it, inserted] =
        index_of.try_emplace(grid_point, static_cast<int>(mesh.vertices.size()));
    if (inserted) {
      Eigen::Vector3d unit(grid_point[0], grid_point[1], grid_point[2]);
      const Eigen::Array3i on_side = Eigen::Array3i(grid_point[0], grid_point[1], grid_point[2]);
      if (((on_side == 0) || (on_side == n)).count() == 1) {
        for (int axis = 0; axis < 3; ++axis) {
          if (on_side[axis] == 0 || on_side[axis] == n) continue;
          unit[axis] +=
              jitter * 2.0 * Jitter(static_cast<unsigned>(3 * mesh.vertices.size() + axis));
        }
      }
      mesh.vertices.push_back((size.cwiseProduct(unit / n) - 0.5 * size).cast<float>());
    }
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis) {
    const int b = (axis + 1) % 3, c = (axis + 2) % 3;  // e_b x e_c = e_axis
    for (const int side : {0, n}) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          std::array<std::array<int, 3>, 4> corners;
          for (int k = 0; k < 4; ++k) {
            corners[k][axis] = side;
            corners[k][b] = i + (k == 1 || k == 2);
            corners[k][c] = j + (k >= 2);
          }
          std::array<int, 4> v;
          for (int k = 0; k < 4; ++k) v[k] = vertex(corners[k]);
          if (side == n) {
            mesh.triangles.emplace_back(v[0], v[1], v[2]);
            mesh.triangles.emplace_back(v[0], v[2], v[3]);
          } else {
            mesh.triangles.emplace_back(v[0], v[2], v[1]);
            mesh.triangles.emplace_back(v[0], v[3], v[2]);
          }
        }
      }
    }
  }
  return mesh;
}

// ---------------------------------------------------------------------------------
// Checks written independently of the simplifier's own.

Eigen::Vector3d Corner(const TriangleMesh& mesh, const Eigen::Vector3i& triangle, int corner) {
  return mesh.vertices[triangle[corner]].cast<double>();
}

double Area(const TriangleMesh& mesh, const Eigen::Vector3i& t) {
  const Eigen::Vector3d a = Corner(mesh, t, 0);
  return 0.5 * (Corner(mesh, t, 1) - a).cross(Corner(mesh, t, 2) - a).norm();
}

double MeanArea(const TriangleMesh& mesh) {
  double total = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) total += Area(mesh, t);
  return total / mesh.triangles.size();
}

double Volume(const TriangleMesh& mesh) {
  double six_volumes = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    six_volumes += Corner(mesh, t, 0).dot(Corner(mesh, t, 1).cross(Corner(mesh, t, 2)));
  }
  return six_volumes / 6.0;
}

// Directed edges that occur more than once or lack their reverse, triangles that repeat
// a vertex, and vertices that no triangle uses.
int TopologyDefects(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> directed_edges;
  int defects = 0;
  std::vector<bool> used(mesh.vertices.size(), false);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) ++defects;
    for (int corner = 0; corner < 3; ++corner) {
      ++directed_edges[{t[corner], t[(corner + 1) % 3]}];
      used.at(t[corner]) = true;
    }
  }
  for (const auto& [edge, count] : directed_edges) {
    const auto reverse = directed_edges.find({edge.second, edge.first});
    if (count != 1 || reverse == directed_edges.end() || reverse->second != 1) ++defects;
  }
  return defects + static_cast<int>(std::count(used.begin(), used.end(), false));
}

// V - E + F: 2 per sphere-like piece, 0 for a torus.
int EulerCharacteristic(const TriangleMesh& mesh) {
  std::set<std::pair<int, int>> edges;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int corner = 0; corner < 3; ++corner) {
      edges.insert(std::minmax(t[corner], t[(corner + 1) % 3]));
    }
  }
  return static_cast<int>(mesh.vertices.size()) - static_cast<int>(edges.size()) +
         static_cast<int>(mesh.triangles.size());
}

bool BitwiseEqual(const TriangleMesh& a, const TriangleMesh& b) {
  return a.vertices.size() == b.vertices.size() && a.triangles.size() == b.triangles.size() &&
         std::memcmp(a.vertices.data(), b.vertices.data(),
                     a.vertices.size() * sizeof(Eigen::Vector3f)) == 0 &&
         std::memcmp(a.triangles.data(), b.triangles.data(),
                     a.triangles.size() * sizeof(Eigen::Vector3i)) == 0;
}

double TorusDistance(const Eigen::Vector3d& p, double major_radius, double tube_radius) {
  return std::hypot(std::hypot(p.x(), p.y()) - major_radius, p.z()) - tube_radius;
}

double BoxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& size) {
  const Eigen::Vector3d outside = p.cwiseAbs() - 0.5 * size;
  return outside.cwiseMax(0.0).norm() + std::min(outside.maxCoeff(), 0.0);
}

// The outward normal of the box face nearest to a point on the box.
Eigen::Vector3d BoxFaceNormal(const Eigen::Vector3d& point, const Eigen::Vector3d& size) {
  int axis = 0;
  point.cwiseQuotient(size).cwiseAbs().maxCoeff(&axis);
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  normal[axis] = point[axis] > 0.0 ? 1.0 : -1.0;
  return normal;
}

// ---------------------------------------------------------------------------------

// 20480 triangles on a sphere of radius 50 mm.
const TriangleMesh& Sphere() {
  static const TriangleMesh sphere = Icosphere(5, 50.0);
  return sphere;
}

TEST(MeshSimplifier, TestMeshesAreClosedAndWoundOutward) {
  const Eigen::Vector3d box_size(60.0, 40.0, 25.0);
  const TriangleMesh box = TessellatedBox(box_size, 24, 0.2);
  for (const TriangleMesh& mesh : {Sphere(), Torus(40.0, 12.0, 160, 60), box}) {
    EXPECT_EQ(TopologyDefects(mesh), 0);
    EXPECT_GT(Volume(mesh), 0.0);
    EXPECT_TRUE(IsClosedOrientedManifold(mesh));
  }
  // The jitter leaves every triangle on its face and facing out.
  for (const Eigen::Vector3i& t : box.triangles) {
    const Eigen::Vector3d a = Corner(box, t, 0), b = Corner(box, t, 1), c = Corner(box, t, 2);
    ASSERT_GT((b - a).cross(c - a).normalized().dot(BoxFaceNormal((a + b + c) / 3, box_size)),
              0.999);
  }
}

TEST(MeshSimplifier, KeepsASphereClosedOrientedAndWithoutDegenerateTriangles) {
  const TriangleMesh simplified = SimplifyMesh(Sphere(), 2000);
  EXPECT_EQ(TopologyDefects(simplified), 0);
  EXPECT_EQ(EulerCharacteristic(simplified), 2);
  EXPECT_EQ(testing::ConnectedComponents(simplified), 1);
  // The contract: no triangle below a thousandth of the input's mean area. The sphere
  // does far better; every triangle still faces outward.
  const double min_area = 1e-3 * MeanArea(Sphere());
  for (const Eigen::Vector3i& t : simplified.triangles) {
    ASSERT_GT(Area(simplified, t), min_area);
    const Eigen::Vector3d a = Corner(simplified, t, 0);
    const Eigen::Vector3d normal =
        (Corner(simplified, t, 1) - a).cross(Corner(simplified, t, 2) - a);
    const Eigen::Vector3d centroid = (a + Corner(simplified, t, 1) + Corner(simplified, t, 2)) / 3;
    ASSERT_GT(normal.normalized().dot(centroid.normalized()), 0.9);
  }
}

TEST(MeshSimplifier, MeetsTheTriangleTarget) {
  // Each collapse removes two triangles, so an odd target ends one below.
  for (const int target : {500, 2000, 2001, 9000}) {
    const TriangleMesh simplified = SimplifyMesh(Sphere(), target);
    EXPECT_EQ(static_cast<int>(simplified.triangles.size()), target - target % 2) << target;
  }
}

TEST(MeshSimplifier, PreservesTheVolumeAndTheSphere) {
  // Any polyhedron with vertices on the sphere lies inside it, and the fewer its
  // triangles the more volume it loses: the regular icosphere subdivisions with fewer
  // triangles (320 and 1280) lose 3.4% and 0.9%; good simplifications lose less.
  struct Case {
    int target;
    int coarser_icosphere_levels;
    double volume_tolerance;  // relative to the input
    double radial_tolerance;  // millimetres, of every vertex
  };
  for (const Case& c : {Case{500, 2, 0.015, 0.5}, Case{2000, 3, 0.004, 0.15}}) {
    const TriangleMesh simplified = SimplifyMesh(Sphere(), c.target);
    EXPECT_NEAR(Volume(simplified) / Volume(Sphere()), 1.0, c.volume_tolerance) << c.target;
    EXPECT_GT(Volume(simplified), Volume(Icosphere(c.coarser_icosphere_levels, 50.0))) << c.target;
    double farthest = 0.0;
    for (const Eigen::Vector3f& v : simplified.vertices) {
      farthest = std::max(farthest, std::abs(v.cast<double>().norm() - 50.0));
    }
    EXPECT_LT(farthest, c.radial_tolerance) << c.target << ": millimetres off the sphere";
  }
}

TEST(MeshSimplifier, KeepsTheTopologyAndShapeOfATorus) {
  const TriangleMesh torus = Torus(40.0, 12.0, 160, 60);
  const TriangleMesh simplified = SimplifyMesh(torus, 1500);
  EXPECT_EQ(static_cast<int>(simplified.triangles.size()), 1500);
  EXPECT_EQ(TopologyDefects(simplified), 0);
  EXPECT_EQ(EulerCharacteristic(simplified), 0);
  EXPECT_EQ(testing::ConnectedComponents(simplified), 1);
  EXPECT_NEAR(Volume(simplified) / Volume(torus), 1.0, 0.01);
  double farthest = 0.0;
  for (const Eigen::Vector3f& v : simplified.vertices) {
    farthest = std::max(farthest, std::abs(TorusDistance(v.cast<double>(), 40.0, 12.0)));
  }
  EXPECT_LT(farthest, 0.2) << "millimetres off the torus";
}

TEST(MeshSimplifier, KeepsABoxFlatAndItsCornersSharp) {
  // On flat faces every collapse costs no error, so only the checks against fold-overs
  // and degenerate triangles keep the irregular faces valid.
  const Eigen::Vector3d size(60.0, 40.0, 25.0);
  const TriangleMesh box = TessellatedBox(size, 24, 0.2);
  const double min_area = 1e-3 * MeanArea(box);
  for (const int target : {1000, 200}) {
    const TriangleMesh simplified = SimplifyMesh(box, target);
    EXPECT_EQ(static_cast<int>(simplified.triangles.size()), target);
    EXPECT_EQ(TopologyDefects(simplified), 0);
    EXPECT_NEAR(Volume(simplified), size.prod(), 1e-4 * size.prod());
    int corners = 0;
    for (const Eigen::Vector3f& v : simplified.vertices) {
      ASSERT_LT(std::abs(BoxDistance(v.cast<double>(), size)), 1e-4) << v.transpose();
      corners += ((v.cast<double>().cwiseAbs() - 0.5 * size).cwiseAbs().maxCoeff() < 1e-4);
    }
    EXPECT_EQ(corners, 8);
    for (const Eigen::Vector3i& t : simplified.triangles) {
      const Eigen::Vector3d a = Corner(simplified, t, 0);
      const Eigen::Vector3d b = Corner(simplified, t, 1);
      const Eigen::Vector3d c = Corner(simplified, t, 2);
      ASSERT_GT(Area(simplified, t), min_area) << target;
      ASSERT_GT((b - a).cross(c - a).normalized().dot(BoxFaceNormal((a + b + c) / 3, size)), 0.999)
          << target << ": a triangle folded over";
    }
  }
}

TEST(MeshSimplifier, IsBitwiseDeterministic) {
  // The box's flat faces give many equal costs, so the order of ties matters.
  for (const TriangleMesh& mesh : {Torus(40.0, 12.0, 160, 60), TessellatedBox({60, 40, 25}, 24)}) {
    const TriangleMesh first = SimplifyMesh(mesh, 1000);
    const TriangleMesh second = SimplifyMesh(mesh, 1000);
    EXPECT_TRUE(BitwiseEqual(first, second));
  }
}

TEST(MeshSimplifier, LeavesAMeshWithinTheTargetUnchanged) {
  const TriangleMesh torus = Torus(40.0, 12.0, 40, 20);
  const int count = static_cast<int>(torus.triangles.size());
  EXPECT_TRUE(BitwiseEqual(SimplifyMesh(torus, count), torus));
  EXPECT_TRUE(BitwiseEqual(SimplifyMesh(torus, count + 1000), torus));
  EXPECT_FALSE(BitwiseEqual(SimplifyMesh(torus, count - 2), torus));
}

TEST(MeshSimplifier, StopsWhereTheLinkConditionBlocks) {
  // An octahedron collapses to a tetrahedron and no further: every collapse of a
  // tetrahedron would leave two triangles back to back.
  TriangleMesh octahedron;
  octahedron.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  octahedron.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                          {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  ASSERT_EQ(TopologyDefects(octahedron), 0);
  const TriangleMesh simplified = SimplifyMesh(octahedron, 0);
  EXPECT_EQ(simplified.triangles.size(), 4u);
  EXPECT_EQ(simplified.vertices.size(), 4u);
  EXPECT_EQ(TopologyDefects(simplified), 0);
  EXPECT_GT(Volume(simplified), 0.0);
}

TEST(MeshSimplifier, SimplifiedAsFarAsItGoesATorusStaysATorus) {
  // Collapsing the last edges around the tube would pinch it: the link condition stops
  // that. The smallest triangulated torus has 14 triangles.
  const TriangleMesh simplified = SimplifyMesh(Torus(40.0, 4.0, 120, 16), 0);
  EXPECT_GE(simplified.triangles.size(), 14u);
  EXPECT_LT(simplified.triangles.size(), 200u);
  EXPECT_EQ(TopologyDefects(simplified), 0);
  EXPECT_EQ(EulerCharacteristic(simplified), 0);
  EXPECT_EQ(testing::ConnectedComponents(simplified), 1);
}

TEST(MeshSimplifier, SimplifiesEveryPieceOfAMeshOfSeveral) {
  // Two spheres 1 mm apart, each staying a closed sphere.
  TriangleMesh pair = Icosphere(3, 10.0);
  const int offset = static_cast<int>(pair.vertices.size());
  const TriangleMesh other = Icosphere(3, 10.0);
  for (const Eigen::Vector3f& v : other.vertices)
    pair.vertices.push_back(v + Eigen::Vector3f(21, 0, 0));
  for (const Eigen::Vector3i& t : other.triangles) pair.triangles.push_back(t.array() + offset);
  const TriangleMesh simplified = SimplifyMesh(pair, 400);
  EXPECT_EQ(simplified.triangles.size(), 400u);
  EXPECT_EQ(TopologyDefects(simplified), 0);
  EXPECT_EQ(testing::ConnectedComponents(simplified), 2);
  EXPECT_EQ(EulerCharacteristic(simplified), 4);
}

TEST(MeshSimplifier, RejectsMeshesThatAreNotClosedOrientedManifolds) {
  const TriangleMesh closed = Icosphere(1, 10.0);
  EXPECT_TRUE(IsClosedOrientedManifold(closed));

  TriangleMesh open = closed;
  open.triangles.pop_back();
  TriangleMesh flipped = closed;
  std::swap(flipped.triangles[3][1], flipped.triangles[3][2]);
  TriangleMesh doubled = closed;
  doubled.triangles.push_back(doubled.triangles[0]);
  TriangleMesh repeated_vertex = closed;
  repeated_vertex.triangles[0][1] = repeated_vertex.triangles[0][0];
  TriangleMesh out_of_range = closed;
  out_of_range.triangles[0][2] = static_cast<int>(closed.vertices.size());
  for (const TriangleMesh& bad : {open, flipped, doubled, repeated_vertex, out_of_range}) {
    EXPECT_FALSE(IsClosedOrientedManifold(bad));
    EXPECT_THROW(SimplifyMesh(bad, 10), std::invalid_argument);
    EXPECT_THROW(SimplifyMesh(bad, 1000), std::invalid_argument) << "checked even when unchanged";
  }
}

}  // namespace
}  // namespace handloop::sim::internal

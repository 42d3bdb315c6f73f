// Geometry checks shared by the mesh tests (header-only: tests/ compiles *_test.cc).
#ifndef HANDLOOP_TESTS_SIM_MESH_TEST_GEOMETRY_H_
#define HANDLOOP_TESTS_SIM_MESH_TEST_GEOMETRY_H_

#include <Eigen/Core>
#include <numeric>
#include <set>
#include <vector>

namespace handloop::sim::testing {

// Distance from a point to a triangle (Ericson, Real-Time Collision Detection 5.1.5).
inline double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  }
  const double denominator = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denominator) + ac * (vc * denominator))).norm();
}

// Number of connected pieces of any mesh with `vertices` and `triangles` members.
template <typename Mesh>
int ConnectedComponents(const Mesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&parent](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const Eigen::Vector3i& t : mesh.triangles) {
    parent[find(t[0])] = find(t[1]);
    parent[find(t[1])] = find(t[2]);
  }
  std::set<int> roots;
  for (int v = 0; v < static_cast<int>(parent.size()); ++v) roots.insert(find(v));
  return static_cast<int>(roots.size());
}

}  // namespace handloop::sim::testing

#endif  // HANDLOOP_TESTS_SIM_MESH_TEST_GEOMETRY_H_

#include "sim/internal/mesh_simplifier.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdint>
#include <iterator>
#include <limits>
#include <queue>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace handloop::sim::internal {
namespace {

// Below this, the cost prefers short edges, which keeps flat regions evenly meshed.
// Both terms are squared lengths, so the balance does not depend on the unit.
constexpr double kLengthCost = 1e-3;
// A collapse may turn no remaining triangle by more than about 70 degrees, nor make one
// smaller than this fraction of the input's mean triangle area.
constexpr double kMinNormalCosine = 0.3;
constexpr double kMinAreaFraction = 1e-3;

// The best place for the vertex that an edge collapses to, and what it costs.
struct Placement {
  double cost;
  Eigen::Vector3d position;
};

// A queued collapse of the edge kept-removed: removed merges into kept. The versions
// tell whether an end has changed since the cost was computed. Kept small (the position
// is computed again when the collapse is applied), since the queue is large and popping
// it is bound by memory.
struct QueuedCollapse {
  double cost;
  int kept;
  int removed;
  int kept_version;
  int removed_version;
};

// Orders the queue cheapest first. Ties go by vertex index, so the order is total and
// the result does not depend on how the standard library breaks them.
struct CostlierThan {
  bool operator()(const QueuedCollapse& a, const QueuedCollapse& b) const {
    return std::tie(a.cost, a.kept, a.removed, a.kept_version, a.removed_version) >
           std::tie(b.cost, b.kept, b.removed, b.kept_version, b.removed_version);
  }
};

class EdgeCollapser {
 public:
  explicit EdgeCollapser(const TriangleMesh& mesh);

  void CollapseUntil(int max_triangles);

  // Survivors keep their order, so the result depends only on the input.
  TriangleMesh Result() const;

 private:
  static double QuadricError(const Eigen::Matrix4d& quadric, const Eigen::Vector3d& position) {
    const Eigen::Vector4d homogeneous(position.x(), position.y(), position.z(), 1.0);
    return homogeneous.dot(quadric * homogeneous);
  }

  // The cheapest of the ends, the midpoint and the quadric's minimum (if it is near
  // the edge) as the place of the vertex that the edge a-b collapses to.
  Placement BestPlacement(int a, int b) const;
  // The collapse of the edge a-b that keeps the smaller index.
  QueuedCollapse QueueEntry(int a, int b) const;
  // The vertices that share a triangle with vertex, sorted, into *neighbours.
  void Neighbours(int vertex, std::vector<int>* neighbours) const;
  bool IsAllowed(int kept, int removed, const Eigen::Vector3d& position);
  void Apply(int kept, int removed, const Eigen::Vector3d& position);
  void DropDeadTriangles(int vertex);

  std::vector<Eigen::Vector3i> triangles_;
  std::vector<std::uint8_t> triangle_alive_;
  int live_triangles_;
  std::vector<Eigen::Vector3d> positions_;
  // Sum of the squared-distance quadrics of the planes of the input triangles that
  // have merged into each vertex.
  std::vector<Eigen::Matrix4d> quadrics_;
  std::vector<std::vector<int>> vertex_triangles_;
  std::vector<std::uint8_t> vertex_removed_;
  std::vector<int> vertex_version_;
  double min_area_ = 0.0;
  std::priority_queue<QueuedCollapse, std::vector<QueuedCollapse>, CostlierThan> queue_;
  // Scratch space of IsAllowed and Apply, kept to save allocations.
  std::vector<int> kept_neighbours_;
  std::vector<int> removed_neighbours_;
  std::vector<int> shared_neighbours_;
};

EdgeCollapser::EdgeCollapser(const TriangleMesh& mesh)
    : triangles_(mesh.triangles),
      triangle_alive_(mesh.triangles.size(), 1),
      live_triangles_(static_cast<int>(mesh.triangles.size())),
      positions_(mesh.vertices.size()),
      quadrics_(mesh.vertices.size(), Eigen::Matrix4d::Zero()),
      vertex_triangles_(mesh.vertices.size()),
      vertex_removed_(mesh.vertices.size(), 0),
      vertex_version_(mesh.vertices.size(), 0) {
  for (size_t v = 0; v < positions_.size(); ++v) {
    positions_[v] = mesh.vertices[v].cast<double>();
    vertex_triangles_[v].reserve(8);  // most vertices have about six triangles
  }
  double total_area = 0.0;
  for (int t = 0; t < static_cast<int>(triangles_.size()); ++t) {
    const Eigen::Vector3i& triangle = triangles_[t];
    const Eigen::Vector3d normal = (positions_[triangle[1]] - positions_[triangle[0]])
                                       .cross(positions_[triangle[2]] - positions_[triangle[0]]);
    const double norm = normal.norm();
    total_area += 0.5 * norm;
    Eigen::Vector4d plane = Eigen::Vector4d::Zero();
    if (norm > 0.0) {
      plane.head<3>() = normal / norm;
      plane[3] = -plane.head<3>().dot(positions_[triangle[0]]);
    }
    for (int corner = 0; corner < 3; ++corner) {
      quadrics_[triangle[corner]] += plane * plane.transpose();
      vertex_triangles_[triangle[corner]].push_back(t);
    }
  }
  if (!triangles_.empty()) min_area_ = kMinAreaFraction * total_area / triangles_.size();
  std::vector<QueuedCollapse> collapses;
  collapses.reserve(3 * triangles_.size() / 2);
  for (const Eigen::Vector3i& triangle : triangles_) {
    for (int corner = 0; corner < 3; ++corner) {
      const int a = triangle[corner];
      const int b = triangle[(corner + 1) % 3];
      if (a < b) collapses.push_back(QueueEntry(a, b));  // each edge once: its twin is b -> a
    }
  }
  queue_ = decltype(queue_)(CostlierThan(), std::move(collapses));
}

void EdgeCollapser::CollapseUntil(int max_triangles) {
  while (live_triangles_ > max_triangles && !queue_.empty()) {
    const QueuedCollapse collapse = queue_.top();
    queue_.pop();
    if (vertex_removed_[collapse.kept] || vertex_removed_[collapse.removed] ||
        vertex_version_[collapse.kept] != collapse.kept_version ||
        vertex_version_[collapse.removed] != collapse.removed_version) {
      continue;  // stale: an end has moved since this cost was computed
    }
    // The ends are as they were when queued, so this is the queued placement.
    const Eigen::Vector3d position = BestPlacement(collapse.kept, collapse.removed).position;
    if (IsAllowed(collapse.kept, collapse.removed, position)) {
      Apply(collapse.kept, collapse.removed, position);
    }
  }
}

Placement EdgeCollapser::BestPlacement(int a, int b) const {
  const Eigen::Matrix4d quadric = quadrics_[a] + quadrics_[b];
  const Eigen::Vector3d midpoint = 0.5 * (positions_[a] + positions_[b]);
  std::array<Eigen::Vector3d, 4> candidates = {positions_[a], positions_[b], midpoint, midpoint};
  const double length = (positions_[b] - positions_[a]).norm();
  const Eigen::LDLT<Eigen::Matrix3d> solver(quadric.topLeftCorner<3, 3>());
  if (solver.info() == Eigen::Success && solver.isPositive()) {
    const Eigen::Vector3d optimum = solver.solve(-quadric.topRightCorner<3, 1>());
    if (optimum.allFinite() && (optimum - midpoint).norm() < length) candidates[3] = optimum;
  }
  Placement best{std::numeric_limits<double>::infinity(), candidates[0]};
  for (const Eigen::Vector3d& candidate : candidates) {
    const double cost = QuadricError(quadric, candidate) + kLengthCost * length * length;
    if (cost < best.cost) best = {cost, candidate};
  }
  return best;
}

QueuedCollapse EdgeCollapser::QueueEntry(int a, int b) const {
  const int kept = std::min(a, b);
  const int removed = std::max(a, b);
  return {BestPlacement(kept, removed).cost, kept, removed, vertex_version_[kept],
          vertex_version_[removed]};
}

void EdgeCollapser::Neighbours(int vertex, std::vector<int>* neighbours) const {
  neighbours->clear();
  for (const int t : vertex_triangles_[vertex]) {
    for (int corner = 0; corner < 3; ++corner) {
      if (triangles_[t][corner] != vertex) neighbours->push_back(triangles_[t][corner]);
    }
  }
  std::sort(neighbours->begin(), neighbours->end());
  neighbours->erase(std::unique(neighbours->begin(), neighbours->end()), neighbours->end());
}

bool EdgeCollapser::IsAllowed(int kept, int removed, const Eigen::Vector3d& position) {
  // Link condition: the ends share exactly the two neighbours opposite the edge. On a
  // closed manifold this keeps the surface a manifold of the same topology, except for a
  // tetrahedron, whose collapse would leave two triangles back to back; the kept vertex
  // must keep at least three neighbours.
  Neighbours(kept, &kept_neighbours_);
  Neighbours(removed, &removed_neighbours_);
  shared_neighbours_.clear();
  std::set_intersection(kept_neighbours_.begin(), kept_neighbours_.end(),
                        removed_neighbours_.begin(), removed_neighbours_.end(),
                        std::back_inserter(shared_neighbours_));
  if (shared_neighbours_.size() != 2) return false;
  if (kept_neighbours_.size() + removed_neighbours_.size() < 3 + 4) return false;
  // No remaining triangle may fold over or shrink to nothing.
  for (const int end : {kept, removed}) {
    for (const int t : vertex_triangles_[end]) {
      const Eigen::Vector3i& triangle = triangles_[t];
      if ((triangle.array() == kept).any() && (triangle.array() == removed).any()) {
        continue;  // one of the two that disappear
      }
      std::array<Eigen::Vector3d, 3> corners;
      for (int corner = 0; corner < 3; ++corner) {
        corners[corner] = triangle[corner] == end ? position : positions_[triangle[corner]];
      }
      const Eigen::Vector3d before = (positions_[triangle[1]] - positions_[triangle[0]])
                                         .cross(positions_[triangle[2]] - positions_[triangle[0]]);
      const Eigen::Vector3d after = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
      if (after.norm() < 2.0 * min_area_ ||
          after.dot(before) < kMinNormalCosine * after.norm() * before.norm()) {
        return false;
      }
    }
  }
  return true;
}

void EdgeCollapser::Apply(int kept, int removed, const Eigen::Vector3d& position) {
  for (const int t : vertex_triangles_[removed]) {
    Eigen::Vector3i& triangle = triangles_[t];
    if ((triangle.array() == kept).any()) {
      triangle_alive_[t] = 0;
      --live_triangles_;
    } else {
      for (int corner = 0; corner < 3; ++corner) {
        if (triangle[corner] == removed) triangle[corner] = kept;
      }
      vertex_triangles_[kept].push_back(t);
    }
  }
  vertex_triangles_[removed].clear();
  vertex_removed_[removed] = 1;
  DropDeadTriangles(kept);
  // The two dead triangles are listed only by the ends and the two vertices opposite
  // the edge, which are neighbours of kept.
  Neighbours(kept, &kept_neighbours_);
  for (const int neighbour : kept_neighbours_) DropDeadTriangles(neighbour);
  positions_[kept] = position;
  quadrics_[kept] += quadrics_[removed];
  ++vertex_version_[kept];
  for (const int neighbour : kept_neighbours_) queue_.push(QueueEntry(kept, neighbour));
}

void EdgeCollapser::DropDeadTriangles(int vertex) {
  std::vector<int>& list = vertex_triangles_[vertex];
  list.erase(
      std::remove_if(list.begin(), list.end(), [this](int t) { return !triangle_alive_[t]; }),
      list.end());
}

TriangleMesh EdgeCollapser::Result() const {
  std::vector<bool> used(positions_.size(), false);
  for (size_t t = 0; t < triangles_.size(); ++t) {
    if (!triangle_alive_[t]) continue;
    for (int corner = 0; corner < 3; ++corner) used[triangles_[t][corner]] = true;
  }
  TriangleMesh mesh;
  std::vector<int> new_index(positions_.size(), -1);
  for (size_t v = 0; v < positions_.size(); ++v) {
    if (!used[v]) continue;
    new_index[v] = static_cast<int>(mesh.vertices.size());
    mesh.vertices.push_back(positions_[v].cast<float>());
  }
  for (size_t t = 0; t < triangles_.size(); ++t) {
    if (!triangle_alive_[t]) continue;
    mesh.triangles.emplace_back(new_index[triangles_[t][0]], new_index[triangles_[t][1]],
                                new_index[triangles_[t][2]]);
  }
  return mesh;
}

}  // namespace

bool IsClosedOrientedManifold(const TriangleMesh& mesh) {
  // The directed edges grouped by their start (a counting sort), so each check looks
  // at one vertex's few edges rather than searching all of them.
  const int num_vertices = static_cast<int>(mesh.vertices.size());
  std::vector<int> first_edge(num_vertices + 1, 0);
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    if ((triangle.array() < 0).any() || (triangle.array() >= num_vertices).any()) return false;
    if (triangle[0] == triangle[1] || triangle[1] == triangle[2] || triangle[2] == triangle[0]) {
      return false;
    }
    for (int corner = 0; corner < 3; ++corner) ++first_edge[triangle[corner] + 1];
  }
  for (int v = 0; v < num_vertices; ++v) first_edge[v + 1] += first_edge[v];
  std::vector<int> edge_end(first_edge.back());
  std::vector<int> filled(first_edge.begin(), first_edge.end() - 1);
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    for (int corner = 0; corner < 3; ++corner) {
      edge_end[filled[triangle[corner]]++] = triangle[(corner + 1) % 3];
    }
  }
  const auto edges_from = [&](int vertex) {
    return std::pair(edge_end.begin() + first_edge[vertex],
                     edge_end.begin() + first_edge[vertex + 1]);
  };
  for (int from = 0; from < num_vertices; ++from) {
    const auto [begin, end] = edges_from(from);
    for (auto edge = begin; edge != end; ++edge) {
      if (std::find(edge + 1, end, *edge) != end) return false;  // the same edge twice
      const auto [reverse_begin, reverse_end] = edges_from(*edge);
      if (std::find(reverse_begin, reverse_end, from) == reverse_end) return false;
    }
  }
  return true;
}

TriangleMesh SimplifyMesh(const TriangleMesh& mesh, int max_triangles) {
  if (!IsClosedOrientedManifold(mesh)) {
    throw std::invalid_argument(
        "SimplifyMesh: the input is not a closed, consistently oriented manifold");
  }
  for (const Eigen::Vector3f& vertex : mesh.vertices) {
    if (!vertex.allFinite()) throw std::invalid_argument("SimplifyMesh: a vertex is not finite");
  }
  if (static_cast<std::int64_t>(mesh.triangles.size()) <= max_triangles) return mesh;
  EdgeCollapser collapser(mesh);
  collapser.CollapseUntil(max_triangles);
  return collapser.Result();
}

}  // namespace handloop::sim::internal

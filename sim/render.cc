#include "sim/render.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "sim/internal/analytic_primitives.h"
#include "sim/internal/embree_scene.h"
#include "sim/internal/render_threads.h"
#include "sim/internal/tile_coverage.h"

namespace handloop::sim {
namespace {

using internal::EmbreeScene;
using internal::kTileHeight;
using internal::kTileWidth;
using internal::MeshHit;
using internal::PixelRect;
using internal::PreparedPrimitive;
using internal::RenderThreadPool;
using internal::ScopedFlushDenormals;

// Row pointers of the requested images; null when not requested.
struct RowTargets {
  float* depth_mm = nullptr;
  std::uint16_t* depth_16u = nullptr;
  std::uint8_t* labels = nullptr;
  std::uint8_t* object_ids = nullptr;
  float* normals = nullptr;  // x y z per pixel
  float* incidence = nullptr;
};

template <typename T>
void ClearSpan(T* row, int x0, int x1) {
  if (row != nullptr && x1 > x0) std::memset(row + x0, 0, sizeof(T) * (x1 - x0));
}

void ClearSpan(const RowTargets& row, int x0, int x1) {
  ClearSpan(row.depth_mm, x0, x1);
  ClearSpan(row.depth_16u, x0, x1);
  ClearSpan(row.labels, x0, x1);
  ClearSpan(row.object_ids, x0, x1);
  ClearSpan(row.normals, 3 * x0, 3 * x1);
  ClearSpan(row.incidence, x0, x1);
}

// Allocates `image` unless it already has the size and type; releases it when not
// wanted. Returns it when wanted, else null.
cv::Mat* Target(bool wanted, int rows, int cols, int type, cv::Mat* image) {
  if (!wanted) {
    image->release();
    return nullptr;
  }
  image->create(rows, cols, type);
  return image;
}

}  // namespace

class DepthRenderer::Impl {
 public:
  Impl(const CameraIntrinsics& intrinsics, const std::vector<Eigen::Vector3i>& triangles,
       int num_vertices, const std::vector<std::uint8_t>& vertex_labels, int threads);

  float* MutableVertices() {
    vertices_written_ = true;
    return scene_->vertices();
  }
  void CommitVertices();
  void SetPrimitives(std::vector<Primitive> primitives);
  void Render(const RenderOutputs& outputs, RenderedFrame* frame);

  const RenderStats& stats() const { return stats_; }
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

 private:
  // Scratch and counters of one render thread, reused across frames.
  struct WorkerState {
    std::vector<MeshHit> mesh_hits;  // kTileHeight rows of the image width
    std::vector<int> row_primitives;
    // Nearest hit per pixel of the row being resolved: depth, and kHitMesh,
    // kHitNothing or the primitive's index.
    std::vector<double> nearest;
    std::vector<int> which;
    RenderStats stats;
  };

  RowTargets RowsAt(int y) const;
  void RenderRows(int worker);
  void ResolveRow(int y, const MeshHit* mesh_hits, WorkerState* state) const;
  void WriteRow(const RowTargets& row, int y, int x0, int x1, const MeshHit* mesh_hits,
                WorkerState* state) const;

  static constexpr int kHitMesh = -1;
  static constexpr int kHitNothing = -2;

  const CameraIntrinsics intrinsics_;
  const int num_threads_;
  // Ray directions per column and row, as in CameraIntrinsics::RayDirection; the
  // float copies are what Embree traces.
  std::vector<double> ray_x_, ray_y_;
  std::vector<float> ray_x_float_, ray_y_float_;

  std::unique_ptr<EmbreeScene> scene_;       // the mesh and its vertex buffer
  std::vector<std::uint8_t> corner_labels_;  // 3 per triangle
  std::vector<unsigned> indices_;            // 3 per triangle
  bool vertices_written_ = false;
  bool committed_ = false;
  std::unique_ptr<internal::TileCoverage> coverage_;  // tiles traced for the mesh
  PixelRect mesh_bounds_;                             // pixels of those tiles

  std::vector<PreparedPrimitive> primitives_;
  std::vector<PixelRect> primitive_bounds_;

  // Per frame, set before the render threads start and read-only while they run.
  PixelRect frame_bounds_;             // union of the mesh's and the visible primitives' bounds
  std::vector<int> frame_primitives_;  // primitives with non-empty bounds
  cv::Mat* targets_[6] = {};  // depth_mm, depth_16u, labels, object_ids, normals, incidence

  std::vector<WorkerState> workers_;
  RenderStats stats_;
  std::unique_ptr<RenderThreadPool> pool_;  // only for threads > 1; stopped first
};

DepthRenderer::Impl::Impl(const CameraIntrinsics& intrinsics,
                          const std::vector<Eigen::Vector3i>& triangles, int num_vertices,
                          const std::vector<std::uint8_t>& vertex_labels, int threads)
    : intrinsics_(intrinsics), num_threads_(threads) {
  if (intrinsics.width <= 0 || intrinsics.height <= 0 || !(intrinsics.fx > 0.0) ||
      !(intrinsics.fy > 0.0) || !std::isfinite(intrinsics.fx) || !std::isfinite(intrinsics.fy) ||
      !std::isfinite(intrinsics.cx) || !std::isfinite(intrinsics.cy)) {
    throw std::invalid_argument("DepthRenderer: intrinsics need width, height, fx, fy > 0");
  }
  if (threads < 1) throw std::invalid_argument("DepthRenderer: threads must be >= 1");
  if (num_vertices < 0) throw std::invalid_argument("DepthRenderer: num_vertices < 0");
  if (!vertex_labels.empty() && static_cast<int>(vertex_labels.size()) != num_vertices) {
    throw std::invalid_argument("DepthRenderer: vertex_labels has " +
                                std::to_string(vertex_labels.size()) + " entries for " +
                                std::to_string(num_vertices) + " vertices");
  }
  corner_labels_.assign(3 * triangles.size(), 0);
  indices_.resize(3 * triangles.size());
  for (size_t i = 0; i < triangles.size(); ++i) {
    for (int corner = 0; corner < 3; ++corner) {
      const int vertex = triangles[i][corner];
      indices_[3 * i + corner] = static_cast<unsigned>(vertex);
      if (vertex < 0 || vertex >= num_vertices) {
        throw std::invalid_argument("DepthRenderer: triangle " + std::to_string(i) +
                                    " indexes vertex " + std::to_string(vertex) + " of " +
                                    std::to_string(num_vertices));
      }
      if (!vertex_labels.empty()) corner_labels_[3 * i + corner] = vertex_labels[vertex];
    }
  }
  coverage_ = std::make_unique<internal::TileCoverage>(intrinsics, kTileWidth, kTileHeight,
                                                       indices_, num_vertices);

  for (int x = 0; x < intrinsics.width; ++x) {
    ray_x_.push_back((x - intrinsics.cx) / intrinsics.fx);
    ray_x_float_.push_back(static_cast<float>(ray_x_.back()));
  }
  for (int y = 0; y < intrinsics.height; ++y) {
    ray_y_.push_back((y - intrinsics.cy) / intrinsics.fy);
    ray_y_float_.push_back(static_cast<float>(ray_y_.back()));
  }

  scene_ = std::make_unique<EmbreeScene>(num_vertices, indices_);

  workers_.resize(threads);
  for (WorkerState& worker : workers_) {
    worker.mesh_hits.resize(static_cast<size_t>(kTileHeight) * intrinsics.width);
    worker.nearest.resize(intrinsics.width);
    worker.which.resize(intrinsics.width);
  }
  if (threads > 1) {
    pool_ = std::make_unique<RenderThreadPool>(threads, [this](int worker) { RenderRows(worker); });
  }
}

void DepthRenderer::Impl::CommitVertices() {
  if (scene_->has_mesh()) {
    ScopedFlushDenormals flush_denormals;
    scene_->Commit();
    if (!coverage_->MarkMesh(scene_->vertices())) {
      // Some vertex is at or behind the camera plane: trace the BVH's whole bounds.
      Eigen::Vector3d lower, upper;
      scene_->Bounds(&lower, &upper);
      coverage_->MarkRect(internal::ProjectedBounds(intrinsics_, lower, upper));
    }
    mesh_bounds_ = coverage_->bounds();
  }
  committed_ = true;
  vertices_written_ = false;
}

void DepthRenderer::Impl::SetPrimitives(std::vector<Primitive> primitives) {
  for (size_t i = 0; i < primitives.size(); ++i) {
    internal::ValidatePrimitive(primitives[i], static_cast<int>(i));
  }
  primitives_.clear();
  primitive_bounds_.clear();
  for (const Primitive& primitive : primitives) {
    primitives_.emplace_back(primitive);
    primitive_bounds_.push_back(primitives_.back().Bounds(intrinsics_));
  }
  frame_primitives_.reserve(primitives_.size());
  for (WorkerState& worker : workers_) worker.row_primitives.reserve(primitives_.size());
}

void DepthRenderer::Impl::Render(const RenderOutputs& outputs, RenderedFrame* frame) {
  if (frame == nullptr) throw std::invalid_argument("DepthRenderer::Render: frame is null");
  if (scene_->has_mesh() && !committed_) {
    throw std::logic_error(
        "DepthRenderer::Render: the mesh vertices were never committed; call CommitVertices "
        "after writing MutableVertices()");
  }
  if (vertices_written_) {
    throw std::logic_error(
        "DepthRenderer::Render: vertices were written (MutableVertices) but not committed; "
        "call CommitVertices first");
  }
  ScopedFlushDenormals flush_denormals;
  const int rows = intrinsics_.height, cols = intrinsics_.width;
  targets_[0] = Target(outputs.depth, rows, cols, CV_32F, &frame->depth_mm);
  targets_[1] = Target(outputs.depth, rows, cols, CV_16U, &frame->depth_16u);
  targets_[2] = Target(outputs.labels, rows, cols, CV_8U, &frame->labels);
  targets_[3] = Target(outputs.object_ids, rows, cols, CV_8U, &frame->object_ids);
  targets_[4] = Target(outputs.normals, rows, cols, CV_32FC3, &frame->normals);
  targets_[5] = Target(outputs.normals, rows, cols, CV_32F, &frame->incidence);

  frame_bounds_ = scene_->has_mesh() ? mesh_bounds_ : PixelRect{};
  frame_primitives_.clear();
  for (size_t i = 0; i < primitives_.size(); ++i) {
    if (primitive_bounds_[i].Empty()) continue;
    frame_primitives_.push_back(static_cast<int>(i));
    frame_bounds_ = internal::Union(frame_bounds_, primitive_bounds_[i]);
  }

  if (pool_) {
    pool_->Run();
  } else {
    RenderRows(0);
  }
  scene_->ThrowIfFailed("tracing rays");

  // Integer sums in worker order: deterministic.
  stats_ = RenderStats{};
  for (const WorkerState& worker : workers_) {
    stats_.rays_cast += worker.stats.rays_cast;
    stats_.hand_hits += worker.stats.hand_hits;
    stats_.primitive_hits += worker.stats.primitive_hits;
  }
}

RowTargets DepthRenderer::Impl::RowsAt(int y) const {
  RowTargets row;
  if (targets_[0]) row.depth_mm = targets_[0]->ptr<float>(y);
  if (targets_[1]) row.depth_16u = targets_[1]->ptr<std::uint16_t>(y);
  if (targets_[2]) row.labels = targets_[2]->ptr<std::uint8_t>(y);
  if (targets_[3]) row.object_ids = targets_[3]->ptr<std::uint8_t>(y);
  if (targets_[4]) row.normals = targets_[4]->ptr<float>(y);
  if (targets_[5]) row.incidence = targets_[5]->ptr<float>(y);
  return row;
}

void DepthRenderer::Impl::RenderRows(int worker) {
  // Fixed interleaved row groups: balanced, and independent of timing.
  WorkerState& state = workers_[worker];
  state.stats = RenderStats{};
  const int num_groups = (intrinsics_.height + kTileHeight - 1) / kTileHeight;
  for (int group = worker; group < num_groups; group += num_threads_) {
    const int y0 = group * kTileHeight;
    const int y_end = std::min(y0 + kTileHeight, intrinsics_.height);
    const bool traces_mesh = scene_->has_mesh() && !mesh_bounds_.Empty() && y0 < mesh_bounds_.y1 &&
                             y_end > mesh_bounds_.y0;
    if (traces_mesh) {
      state.stats.rays_cast +=
          scene_->TraceTileRow(*coverage_, y0, y_end, intrinsics_.width, ray_x_float_.data(),
                               ray_y_float_.data(), state.mesh_hits.data());
    }
    for (int y = y0; y < y_end; ++y) {
      const bool row_has_mesh = traces_mesh && mesh_bounds_.ContainsRow(y);
      ResolveRow(y, row_has_mesh ? &state.mesh_hits[(y - y0) * intrinsics_.width] : nullptr,
                 &state);
    }
  }
}

void DepthRenderer::Impl::ResolveRow(int y, const MeshHit* mesh_hits, WorkerState* state) const {
  const RowTargets row = RowsAt(y);
  const int width = intrinsics_.width;
  if (!frame_bounds_.ContainsRow(y)) {
    ClearSpan(row, 0, width);
    return;
  }
  const int x0 = frame_bounds_.x0, x1 = frame_bounds_.x1;
  ClearSpan(row, 0, x0);
  ClearSpan(row, x1, width);
  std::vector<int>& row_primitives = state->row_primitives;  // capacity reserved
  row_primitives.clear();
  for (int index : frame_primitives_) {
    if (primitive_bounds_[index].ContainsRow(y)) row_primitives.push_back(index);
  }
  if (mesh_hits == nullptr && row_primitives.empty()) {
    ClearSpan(row, x0, x1);
    return;
  }
  // Nearest of the mesh and the primitives, per pixel.
  double* nearest = state->nearest.data();
  int* which = state->which.data();
  std::fill(nearest + x0, nearest + x1, std::numeric_limits<double>::infinity());
  std::fill(which + x0, which + x1, kHitNothing);
  if (mesh_hits != nullptr) {
    for (int x = mesh_bounds_.x0; x < mesh_bounds_.x1; ++x) {
      if (mesh_hits[x].t != internal::kNoMeshHit) {
        nearest[x] = mesh_hits[x].t;
        which[x] = kHitMesh;
      }
    }
  }
  for (int index : row_primitives) {
    // Strictly nearer only: ties keep the mesh or the earlier primitive.
    const int begin = std::max(primitive_bounds_[index].x0, x0);
    const int end = std::min(primitive_bounds_[index].x1, x1);
    if (begin < end) {
      primitives_[index].IntersectSpan(&ray_x_[begin], ray_y_[y], end - begin, index,
                                       nearest + begin, which + begin);
    }
  }
  WriteRow(row, y, x0, x1, mesh_hits, state);
}

void DepthRenderer::Impl::WriteRow(const RowTargets& row, int y, int x0, int x1,
                                   const MeshHit* mesh_hits, WorkerState* state) const {
  const double* nearest = state->nearest.data();
  const int* which = state->which.data();
  // One simple loop per image: misses write 0, and nearest is +inf exactly there.
  std::int64_t hand_hits = 0, primitive_hits = 0;
  for (int x = x0; x < x1; ++x) {
    hand_hits += which[x] == kHitMesh;
    primitive_hits += which[x] >= 0;
  }
  state->stats.hand_hits += hand_hits;
  state->stats.primitive_hits += primitive_hits;
  const auto depth = [nearest](int x) {
    return nearest[x] < std::numeric_limits<double>::infinity() ? static_cast<float>(nearest[x])
                                                                : 0.f;
  };
  if (row.depth_mm) {
    for (int x = x0; x < x1; ++x) row.depth_mm[x] = depth(x);
  }
  if (row.depth_16u) {
    // Round half up; depths beyond the format read as "no measurement".
    for (int x = x0; x < x1; ++x) {
      const float z = depth(x);
      row.depth_16u[x] = z < 65535.f ? static_cast<std::uint16_t>(static_cast<double>(z) + 0.5) : 0;
    }
  }
  if (row.labels) {
    for (int x = x0; x < x1; ++x) {
      std::uint8_t label = 0;
      if (which[x] == kHitMesh) {
        // The corner with the largest barycentric weight; ties go to the lower corner.
        const MeshHit& hit = mesh_hits[x];
        const float weights[3] = {1.f - hit.u - hit.v, hit.u, hit.v};
        int corner = 0;
        if (weights[1] > weights[corner]) corner = 1;
        if (weights[2] > weights[corner]) corner = 2;
        label = corner_labels_[3 * static_cast<size_t>(hit.triangle) + corner];
      }
      row.labels[x] = label;
    }
  }
  if (row.object_ids) {
    for (int x = x0; x < x1; ++x) {
      const int hit = which[x];
      row.object_ids[x] = hit == kHitNothing ? std::uint8_t{kObjectNone}
                          : hit == kHitMesh  ? std::uint8_t{kObjectHand}
                                             : primitives_[hit].object_id();
    }
  }
  if (row.normals) {
    for (int x = x0; x < x1; ++x) {
      const int hit = which[x];
      const Eigen::Vector3d direction(ray_x_[x], ray_y_[y], 1.0);
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      if (hit == kHitMesh) {
        const float* ng = mesh_hits[x].normal;
        normal = Eigen::Vector3d(ng[0], ng[1], ng[2]).normalized();
        if (normal.dot(direction) > 0.0) normal = -normal;
      } else if (hit != kHitNothing) {
        normal = primitives_[hit].Normal(nearest[x] * direction, direction);
      }
      for (int axis = 0; axis < 3; ++axis) {
        row.normals[3 * x + axis] = static_cast<float>(normal[axis]);
      }
      row.incidence[x] = hit == kHitNothing ? 0.f
                                            : static_cast<float>(std::acos(std::min(
                                                  1.0, -normal.dot(direction) / direction.norm())));
    }
  }
}

DepthRenderer::DepthRenderer(const CameraIntrinsics& intrinsics,
                             const std::vector<Eigen::Vector3i>& triangles, int num_vertices,
                             const std::vector<std::uint8_t>& vertex_labels, int threads)
    : impl_(std::make_unique<Impl>(intrinsics, triangles, num_vertices, vertex_labels, threads)) {}

DepthRenderer::~DepthRenderer() = default;

float* DepthRenderer::MutableVertices() { return impl_->MutableVertices(); }
void DepthRenderer::CommitVertices() { impl_->CommitVertices(); }
void DepthRenderer::SetPrimitives(std::vector<Primitive> primitives) {
  impl_->SetPrimitives(std::move(primitives));
}
void DepthRenderer::Render(const RenderOutputs& outputs, RenderedFrame* frame) {
  impl_->Render(outputs, frame);
}
const RenderStats& DepthRenderer::stats() const { return impl_->stats(); }
const CameraIntrinsics& DepthRenderer::intrinsics() const { return impl_->intrinsics(); }

}  // namespace handloop::sim

#include "sim/render.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "sim/internal/depth_renderer_impl.h"

namespace handloop::sim {
namespace {

using internal::EmbreeScene;
using internal::InverseRayNorms;
using internal::kHitMesh;
using internal::kHitNothing;
using internal::kTileHeight;
using internal::kTileWidth;
using internal::MeshHit;
using internal::MeshWins;
using internal::PixelRect;
using internal::PlanesSpan;
using internal::PointRect;
using internal::PrimitiveCosIncidence;
using internal::RenderThreadPool;
using internal::RowTargets;
using internal::ScopedFlushDenormals;
using internal::WriteDepths;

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
  ClearSpan(row.cos_incidence, x0, x1);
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
  inverse_ray_norms_.resize(static_cast<size_t>(intrinsics.width) * intrinsics.height);
  std::vector<double> row_y(intrinsics.width);
  for (int y = 0; y < intrinsics.height; ++y) {
    std::fill(row_y.begin(), row_y.end(), ray_y_[y]);
    InverseRayNorms(ray_x_.data(), row_y.data(), intrinsics.width,
                    &inverse_ray_norms_[static_cast<size_t>(y) * intrinsics.width]);
  }

  scene_ = std::make_unique<EmbreeScene>(num_vertices, indices_);

  workers_.resize(threads);
  for (WorkerState& worker : workers_) {
    worker.mesh_hits.resize(static_cast<size_t>(kTileHeight) * intrinsics.width);
    worker.depth.resize(intrinsics.width);
    worker.which.resize(intrinsics.width);
    worker.exact.resize(intrinsics.width);
    worker.ids.resize(intrinsics.width);
    worker.cosines.resize(intrinsics.width);
  }
  if (threads > 1) {
    pool_ = std::make_unique<RenderThreadPool>(threads, [this](int worker) { RenderRows(worker); });
  }
}

void DepthRenderer::Impl::CommitVertices() {
  if (scene_->has_mesh()) {
    ScopedFlushDenormals flush_denormals;
    scene_->Commit();
    Eigen::Vector3d lower, upper;
    scene_->Bounds(&lower, &upper);
    if (!coverage_->MarkMesh(scene_->vertices())) {
      // Some vertex is at or behind the camera plane: trace the BVH's whole bounds.
      coverage_->MarkRect(internal::ProjectedBounds(intrinsics_, lower, upper));
    }
    mesh_bounds_ = coverage_->bounds();
    mesh_points_ = internal::ProjectedPointBounds(intrinsics_, lower, upper);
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
  primitive_points_.clear();
  planes_.clear();
  shapes_.clear();
  for (const Primitive& primitive : primitives) {
    const int index = static_cast<int>(primitives_.size());
    primitives_.emplace_back(primitive);
    primitive_bounds_.push_back(primitives_.back().Bounds(intrinsics_));
    primitive_points_.push_back(primitives_.back().PointBounds(intrinsics_));
    const PointRect& points = primitive_points_.back();
    if (primitives_.back().is_plane()) {
      planes_.push_back(index);
    } else if (points.x0 <= points.x1 && points.y0 <= points.y1) {
      shapes_.push_back(index);
    }
  }
  frame_primitives_.reserve(primitives_.size());
  for (WorkerState& worker : workers_) {
    worker.row_planes.reserve(primitives_.size());
    worker.row_shapes.reserve(primitives_.size());
  }
}

void DepthRenderer::Impl::CheckCommitted(const char* caller) const {
  if (scene_->has_mesh() && !committed_) {
    throw std::logic_error(std::string(caller) +
                           ": the mesh vertices were never committed; call CommitVertices "
                           "after writing MutableVertices()");
  }
  if (vertices_written_) {
    throw std::logic_error(std::string(caller) +
                           ": vertices were written (MutableVertices) but not committed; "
                           "call CommitVertices first");
  }
}

void DepthRenderer::Impl::Render(const RenderOutputs& outputs, RenderedFrame* frame) {
  if (frame == nullptr) throw std::invalid_argument("DepthRenderer::Render: frame is null");
  CheckCommitted("DepthRenderer::Render");
  ScopedFlushDenormals flush_denormals;
  const int rows = intrinsics_.height, cols = intrinsics_.width;
  targets_[0] = Target(outputs.depth, rows, cols, CV_32F, &frame->depth_mm);
  targets_[1] = Target(outputs.depth, rows, cols, CV_16U, &frame->depth_16u);
  targets_[2] = Target(outputs.labels, rows, cols, CV_8U, &frame->labels);
  targets_[3] = Target(outputs.object_ids, rows, cols, CV_8U, &frame->object_ids);
  targets_[4] = Target(outputs.normals, rows, cols, CV_32FC3, &frame->normals);
  targets_[5] = Target(outputs.normals, rows, cols, CV_32F, &frame->incidence);
  targets_[6] = Target(outputs.cos_incidence, rows, cols, CV_32F, &frame->cos_incidence);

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
  if (targets_[6]) row.cos_incidence = targets_[6]->ptr<float>(y);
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
      const bool cosines = targets_[6] != nullptr;
      state.stats.rays_cast +=
          scene_->TraceTileRow(*coverage_, y0, y_end, intrinsics_.width, ray_x_float_.data(),
                               ray_y_float_.data(), cosines, state.mesh_hits.data());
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
  std::vector<int>& row_planes = state->row_planes;  // capacities reserved
  std::vector<int>& row_shapes = state->row_shapes;
  row_planes.clear();
  row_shapes.clear();
  for (int index : frame_primitives_) {
    if (!primitive_bounds_[index].ContainsRow(y)) continue;
    (primitives_[index].is_plane() ? row_planes : row_shapes).push_back(index);
  }
  if (mesh_hits == nullptr && row_planes.empty() && row_shapes.empty()) {
    ClearSpan(row, x0, x1);
    return;
  }
  // Nearest of the planes, the mesh and the shapes, per pixel, in that order; ties
  // go by rank (mesh, then primitive index) whatever the order. Object ids and
  // cosines go straight to the frame when it wants them.
  float* depth = state->depth.data();
  int* which = state->which.data();
  std::uint8_t* ids = row.object_ids ? row.object_ids : state->ids.data();
  const bool want_cosines = row.cos_incidence != nullptr;
  float* cosines = want_cosines ? row.cos_incidence : state->cosines.data();
  if (row_planes.empty()) {
    std::fill(depth + x0, depth + x1, std::numeric_limits<float>::infinity());
    std::fill(which + x0, which + x1, kHitNothing);
    std::fill(ids + x0, ids + x1, std::uint8_t{kObjectNone});
    std::fill(cosines + x0, cosines + x1, 0.f);
  } else {
    const float* inverse_norms = &inverse_ray_norms_[static_cast<size_t>(y) * width + x0];
    PlanesSpan<false>(primitives_, row_planes, &ray_x_[x0], &ray_y_[y], inverse_norms, x1 - x0,
                      depth + x0, which + x0, ids + x0, want_cosines ? cosines + x0 : nullptr);
  }
  if (mesh_hits != nullptr) {
    for (int x = mesh_bounds_.x0; x < mesh_bounds_.x1; ++x) {
      const MeshHit& hit = mesh_hits[x];
      if (!MeshWins(hit, depth[x])) continue;
      depth[x] = hit.t;
      which[x] = kHitMesh;
      ids[x] = kObjectHand;
      cosines[x] = hit.cos_incidence;
    }
  }
  if (!row_shapes.empty()) ResolveShapes(y, x0, x1, want_cosines, state, ids, cosines);
  WriteRow(row, y, x0, x1, mesh_hits, state);
}

void DepthRenderer::Impl::ResolveShapes(int y, int x0, int x1, bool want_cosines,
                                        WorkerState* state, std::uint8_t* ids,
                                        float* cosines) const {
  // Over the union of the shapes' spans, in double: the nearest so far, then each
  // shape in index order.
  int begin = x1, end = x0;
  for (int index : state->row_shapes) {
    begin = std::min(begin, std::max(primitive_bounds_[index].x0, x0));
    end = std::max(end, std::min(primitive_bounds_[index].x1, x1));
  }
  float* depth = state->depth.data();
  int* which = state->which.data();
  double* exact = state->exact.data();
  for (int x = begin; x < end; ++x) exact[x] = depth[x];
  for (int index : state->row_shapes) {
    const int shape_begin = std::max(primitive_bounds_[index].x0, x0);
    const int shape_end = std::min(primitive_bounds_[index].x1, x1);
    if (shape_begin < shape_end) {
      primitives_[index].IntersectSpan(&ray_x_[shape_begin], ray_y_[y], shape_end - shape_begin,
                                       index, exact + shape_begin, which + shape_begin);
    }
  }
  for (int x = begin; x < end; ++x) {
    const int hit = which[x];
    if (hit < 0 || primitives_[hit].is_plane()) continue;
    depth[x] = static_cast<float>(exact[x]);
    ids[x] = primitives_[hit].object_id();
    if (want_cosines) {
      cosines[x] = PrimitiveCosIncidence(primitives_[hit], exact[x], ray_x_[x], ray_y_[y]);
    }
  }
}

void DepthRenderer::Impl::WriteRow(const RowTargets& row, int y, int x0, int x1,
                                   const MeshHit* mesh_hits, WorkerState* state) const {
  const float* depth = state->depth.data();
  const int* which = state->which.data();
  // Misses write 0, and depth is +inf exactly there. Object ids and cosines are
  // written already.
  int hand_hits = 0, primitive_hits = 0;  // 32-bit lanes vectorize better
  for (int x = x0; x < x1; ++x) {
    hand_hits += which[x] == kHitMesh;
    primitive_hits += which[x] >= 0;
  }
  state->stats.hand_hits += hand_hits;
  state->stats.primitive_hits += primitive_hits;
  // Round half up; depths beyond the format read as "no measurement".
  WriteDepths(depth + x0, x1 - x0, row.depth_mm ? row.depth_mm + x0 : nullptr,
              row.depth_16u ? row.depth_16u + x0 : nullptr);
  if (row.labels) {
    // Only the mesh's pixels (within its bounds, on a row it covers) have a label.
    ClearSpan(row.labels, x0, x1);
    const int mesh_x0 = mesh_hits ? std::max(x0, mesh_bounds_.x0) : x1;
    const int mesh_x1 = mesh_hits ? std::min(x1, mesh_bounds_.x1) : x1;
    for (int x = mesh_x0; x < mesh_x1; ++x) {
      std::uint8_t label = 0;
      if (which[x] == kHitMesh) {
        // The corner with the largest barycentric weight; ties go to the lower corner.
        // In scalars, not an array indexed by the corner so far: selects, not loads.
        const MeshHit& hit = mesh_hits[x];
        const float w0 = 1.f - hit.u - hit.v;
        const bool second = hit.u > w0;
        const float best = second ? hit.u : w0;
        const int corner = hit.v > best ? 2 : (second ? 1 : 0);
        label = corner_labels_[3 * static_cast<size_t>(hit.triangle) + corner];
      }
      row.labels[x] = label;
    }
  }
  if (row.normals) {
    const double* exact = state->exact.data();
    for (int x = x0; x < x1; ++x) {
      const int hit = which[x];
      const Eigen::Vector3d direction(ray_x_[x], ray_y_[y], 1.0);
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      if (hit == kHitMesh) {
        const float* ng = mesh_hits[x].normal;
        normal = Eigen::Vector3d(ng[0], ng[1], ng[2]).normalized();
        if (normal.dot(direction) > 0.0) normal = -normal;
      } else if (hit != kHitNothing) {
        // A plane's normal does not depend on the point; a shape's double depth
        // is in exact.
        const double t = primitives_[hit].is_plane() ? depth[x] : exact[x];
        normal = primitives_[hit].Normal(t * direction, direction);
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
void DepthRenderer::TraceRays(const float* points_xy, int count, RayHit* hits) const {
  impl_->TraceRays(points_xy, count, hits);
}
const RenderStats& DepthRenderer::stats() const { return impl_->stats(); }
const CameraIntrinsics& DepthRenderer::intrinsics() const { return impl_->intrinsics(); }

}  // namespace handloop::sim

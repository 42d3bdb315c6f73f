// The depth renderer's implementation class (sim/render.h), shared by the files that
// define it: sim/render.cc (set-up, BVH refits, Render) and sim/render_trace_rays.cc
// (TraceRays). Internal to the renderer, not public API.
#ifndef HANDLOOP_SIM_INTERNAL_DEPTH_RENDERER_IMPL_H_
#define HANDLOOP_SIM_INTERNAL_DEPTH_RENDERER_IMPL_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "sim/internal/analytic_primitives.h"
#include "sim/internal/embree_scene.h"
#include "sim/internal/render_spans.h"
#include "sim/internal/render_threads.h"
#include "sim/internal/tile_coverage.h"
#include "sim/render.h"

namespace handloop::sim {
namespace internal {

// Row pointers of the requested images; null when not requested.
struct RowTargets {
  float* depth_mm = nullptr;
  std::uint16_t* depth_16u = nullptr;
  std::uint8_t* labels = nullptr;
  std::uint8_t* object_ids = nullptr;
  float* normals = nullptr;  // x y z per pixel
  float* incidence = nullptr;
  float* cos_incidence = nullptr;
};

// The mesh's hit replaces the nearest so far when it is as near or nearer (the
// mesh wins ties); a miss (t = +inf) never does.
inline bool MeshWins(const MeshHit& hit, float depth) {
  return hit.t < internal::kNoMeshHit && hit.t <= depth;
}

}  // namespace internal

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
  void TraceRays(const float* points_xy, int count, RayHit* hits) const;

  const RenderStats& stats() const { return stats_; }
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

 private:
  // Scratch and counters of one render thread, reused across frames.
  struct WorkerState {
    std::vector<internal::MeshHit> mesh_hits;  // kTileHeight rows of the image width
    std::vector<int> row_planes, row_shapes;   // the row's primitives, in index order
    // The row being resolved, per pixel: the nearest depth (+inf: nothing) and what
    // it is (kHitMesh, kHitNothing or the primitive's index); the shapes' double
    // depths; object ids and cosines when the frame does not want them.
    std::vector<float> depth;
    std::vector<int> which;
    std::vector<double> exact;
    std::vector<std::uint8_t> ids;
    std::vector<float> cosines;
    RenderStats stats;
  };

  internal::RowTargets RowsAt(int y) const;
  void RenderRows(int worker);
  void ResolveRow(int y, const internal::MeshHit* mesh_hits, WorkerState* state) const;
  void ResolveShapes(int y, int x0, int x1, bool want_cosines, WorkerState* state,
                     std::uint8_t* ids, float* cosines) const;
  void WriteRow(const internal::RowTargets& row, int y, int x0, int x1,
                const internal::MeshHit* mesh_hits, WorkerState* state) const;
  void CheckCommitted(const char* caller) const;

  const CameraIntrinsics intrinsics_;
  const int num_threads_;
  // Ray directions per column and row, as in CameraIntrinsics::RayDirection; the
  // float copies are what Embree traces.
  std::vector<double> ray_x_, ray_y_;
  std::vector<float> ray_x_float_, ray_y_float_;
  // InverseRayNorms per pixel (row-major), for plane cosines.
  std::vector<float> inverse_ray_norms_;

  std::unique_ptr<internal::EmbreeScene> scene_;  // the mesh and its vertex buffer
  std::vector<std::uint8_t> corner_labels_;       // 3 per triangle
  std::vector<unsigned> indices_;                 // 3 per triangle
  bool vertices_written_ = false;
  bool committed_ = false;
  std::unique_ptr<internal::TileCoverage> coverage_;  // tiles traced for the mesh
  internal::PixelRect mesh_bounds_;                   // pixels of those tiles
  internal::PointRect mesh_points_;  // image points whose rays may hit the mesh, for TraceRays

  std::vector<internal::PreparedPrimitive> primitives_;
  std::vector<internal::PixelRect> primitive_bounds_;
  std::vector<internal::PointRect> primitive_points_;  // for TraceRays
  // Indices of the planes, and of the other primitives ("shapes") that can be hit
  // at all, in index order: planes take the float fast path.
  std::vector<int> planes_, shapes_;

  // Per frame, set before the render threads start and read-only while they run.
  internal::PixelRect frame_bounds_;   // union of the mesh's and the visible primitives' bounds
  std::vector<int> frame_primitives_;  // primitives with non-empty bounds
  // depth_mm, depth_16u, labels, object_ids, normals, incidence, cos_incidence
  cv::Mat* targets_[7] = {};

  std::vector<WorkerState> workers_;
  RenderStats stats_;
  std::unique_ptr<internal::RenderThreadPool> pool_;  // only for threads > 1; stopped first
};

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_INTERNAL_DEPTH_RENDERER_IMPL_H_

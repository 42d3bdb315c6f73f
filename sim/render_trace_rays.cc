// DepthRenderer::TraceRays: the sensor model's sub-pixel rays, with Render's
// nearest-hit rules (sim/render.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim/internal/depth_renderer_impl.h"

namespace handloop::sim {
namespace {

using internal::InverseRayNorms;
using internal::kHitMesh;
using internal::kHitNothing;
using internal::MeshHit;
using internal::MeshWins;
using internal::PlanesSpan;
using internal::PreparedPrimitive;
using internal::PrimitiveCosIncidence;
using internal::ScopedFlushDenormals;

}  // namespace

void DepthRenderer::Impl::TraceRays(const float* points_xy, int count, RayHit* hits) const {
  if (count < 0 || (count > 0 && (points_xy == nullptr || hits == nullptr))) {
    throw std::invalid_argument("DepthRenderer::TraceRays: bad arguments");
  }
  CheckCommitted("DepthRenderer::TraceRays");
  ScopedFlushDenormals flush_denormals;
  // Render's steps, over chunks of rays instead of image rows; the chunks live on
  // the stack, so concurrent calls share nothing. A chunk holds whole packets.
  constexpr int kChunk = 128;
  alignas(64) double ray_x[kChunk], ray_y[kChunk];
  alignas(64) float depth[kChunk], cosines[kChunk], inverse_norms[kChunk];
  alignas(64) float directions[2 * kChunk];
  alignas(64) int which[kChunk], traced[kChunk];
  alignas(64) std::uint8_t ids[kChunk];
  MeshHit mesh_hits[kChunk];
  const double cx = intrinsics_.cx, cy = intrinsics_.cy;
  const double fx = intrinsics_.fx, fy = intrinsics_.fy;
  for (int first = 0; first < count; first += kChunk) {
    const int n = std::min(kChunk, count - first);
    const float* points = points_xy + 2 * static_cast<size_t>(first);
    for (int i = 0; i < n; ++i) {
      ray_x[i] = (points[2 * i] - cx) / fx;
      ray_y[i] = (points[2 * i + 1] - cy) / fy;
    }
    if (planes_.empty()) {
      std::fill(depth, depth + n, std::numeric_limits<float>::infinity());
      std::fill(which, which + n, kHitNothing);
      std::fill(ids, ids + n, std::uint8_t{kObjectNone});
      std::fill(cosines, cosines + n, 0.f);
    } else {
      InverseRayNorms(ray_x, ray_y, n, inverse_norms);
      PlanesSpan<true>(primitives_, planes_, ray_x, ray_y, inverse_norms, n, depth, which, ids,
                       cosines);
    }
    if (scene_->has_mesh()) {
      int num_traced = 0;
      for (int i = 0; i < n; ++i) {
        if (!mesh_points_.Contains(points[2 * i], points[2 * i + 1])) continue;
        directions[2 * num_traced] = static_cast<float>(ray_x[i]);
        directions[2 * num_traced + 1] = static_cast<float>(ray_y[i]);
        traced[num_traced++] = i;
      }
      if (num_traced > 0) {
        scene_->TraceDirections(directions, num_traced, mesh_hits);
        scene_->ThrowIfFailed("tracing rays");
      }
      for (int k = 0; k < num_traced; ++k) {
        const int i = traced[k];
        if (!MeshWins(mesh_hits[k], depth[i])) continue;
        depth[i] = mesh_hits[k].t;
        which[i] = kHitMesh;
        ids[i] = kObjectHand;
        cosines[i] = mesh_hits[k].cos_incidence;
      }
    }
    for (int i = 0; i < n && !shapes_.empty(); ++i) {
      const double px = points[2 * i], py = points[2 * i + 1];
      const Eigen::Vector3d direction(ray_x[i], ray_y[i], 1.0);
      double nearest = depth[i];
      int nearest_which = which[i];
      for (int index : shapes_) {
        if (!primitive_points_[index].Contains(px, py)) continue;
        const double t = primitives_[index].Intersect(direction);
        if (t < nearest || (t == nearest && t < std::numeric_limits<double>::infinity() &&
                            index < nearest_which)) {
          nearest = t;
          nearest_which = index;
        }
      }
      if (nearest_which < 0 || primitives_[nearest_which].is_plane()) continue;
      const PreparedPrimitive& shape = primitives_[nearest_which];
      depth[i] = static_cast<float>(nearest);
      which[i] = nearest_which;
      ids[i] = shape.object_id();
      cosines[i] = PrimitiveCosIncidence(shape, nearest, ray_x[i], ray_y[i]);
    }
    for (int i = 0; i < n; ++i) {
      const bool hit = depth[i] < std::numeric_limits<float>::infinity();
      hits[first + i].z = hit ? depth[i] : 0.f;
      hits[first + i].cos_incidence = hit ? cosines[i] : 0.f;
      hits[first + i].object_id = ids[i];
    }
  }
}

}  // namespace handloop::sim

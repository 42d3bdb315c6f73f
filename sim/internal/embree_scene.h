// The depth renderer's Embree side (sim/render.h): the device and the scene of its
// one dynamic triangle mesh, Embree's errors turned into exceptions, and the mesh
// traced in 16-ray packets over the tiles it may cover. Internal to the renderer,
// not public API.
#ifndef HANDLOOP_SIM_INTERNAL_EMBREE_SCENE_H_
#define HANDLOOP_SIM_INTERNAL_EMBREE_SCENE_H_

#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "sim/internal/tile_coverage.h"

namespace handloop::sim::internal {

// One rtcIntersect16 packet traces a kTileWidth x kTileHeight block of pixels. A
// square block keeps the rays coherent: on a 10k-triangle sphere at 400 mm, 4x2
// packets of 8 traced 1.6x faster than rows of 8, and 4x4 packets of 16 a further
// 1.25x faster than 4x2 (Embree runs 16-wide packets as two 8-wide ones without
// AVX-512).
inline constexpr int kTileWidth = 4;
inline constexpr int kTileHeight = 4;

inline constexpr float kNoMeshHit = std::numeric_limits<float>::infinity();

// Embree's answer for one pixel or ray; only t is set on a miss. No member
// initializers, so that TraceRays' stack buffers cost nothing to declare.
struct MeshHit {
  float t;  // z depth, kNoMeshHit on a miss
  unsigned triangle;
  float u;  // barycentric weights of vertices 1 and 2
  float v;
  float normal[3];  // unnormalized geometric normal
  // |cos| of the angle between the normal and the traced ray (float), computed per
  // packet where it vectorizes.
  float cos_incidence;
};

// Collects Embree's errors. Its callback must not throw through the C API, so the
// first error is kept and thrown after the call that raised it.
class EmbreeErrors {
 public:
  static void Callback(void* user, RTCError code, const char* message);
  // Throws std::runtime_error "Embree failed while <during>: ..." if an error was
  // reported since the last call, and forgets it.
  void ThrowIfAny(const char* during);

 private:
  std::mutex mutex_;
  std::string first_;
};

// An Embree device (on one internal thread, so BVH builds do not depend on the
// render thread count) and a scene holding the mesh over a vertex buffer it shares
// with Embree.
class EmbreeScene {
 public:
  // indices: 3 per triangle, each < num_vertices (checked by the caller); no
  // triangles gives a scene without geometry. The vertices start zeroed. Throws
  // std::runtime_error when Embree fails.
  EmbreeScene(int num_vertices, const std::vector<unsigned>& indices);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // x y z per vertex (stride 3 floats), camera frame, read by Embree on Commit.
  float* vertices() { return vertices_.data(); }
  const float* vertices() const { return vertices_.data(); }
  bool has_mesh() const { return mesh_ != nullptr; }

  // Builds the BVH on the first call, refits it to the vertices later. Only with a
  // mesh; call with denormals flushed. Throws std::runtime_error when Embree fails.
  void Commit();
  // The BVH's bounds as of the last Commit (camera frame).
  void Bounds(Eigen::Vector3d* lower, Eigen::Vector3d* upper) const;

  // Traces the pixel rows [y0, y_end) of tile row y0 / kTileHeight across the
  // columns of coverage.bounds(), tile by tile: rays of the covered tiles go to
  // Embree, the other tiles' pixels are written as misses. Pixel (x, y) goes to
  // hits[(y - y0) * width + x]. ray_x and ray_y are the float ray directions per
  // column and row; coverage has kTileWidth x kTileHeight tiles. Hits get their
  // cos_incidence only with `cosines`. Returns the number of rays traced. Embree's
  // errors are left for ThrowIfFailed.
  std::int64_t TraceTileRow(const TileCoverage& coverage, int y0, int y_end, int width,
                            const float* ray_x, const float* ray_y, bool cosines,
                            MeshHit* hits) const;

  // Traces count rays of directions (x, y, 1), x y pairs in directions_xy, in
  // packets of 16 in the order given (give neighbouring rays together). hits[i] is
  // ray i's. Safe to call from several threads at once. Embree's errors are left for
  // ThrowIfFailed.
  void TraceDirections(const float* directions_xy, int count, MeshHit* hits) const;

  // Throws std::runtime_error if Embree reported an error since the last check.
  void ThrowIfFailed(const char* during) { errors_.ThrowIfAny(during); }

 private:
  struct DeviceDeleter {
    void operator()(RTCDeviceTy* device) const { rtcReleaseDevice(device); }
  };
  struct SceneDeleter {
    void operator()(RTCSceneTy* scene) const { rtcReleaseScene(scene); }
  };
  struct GeometryDeleter {
    void operator()(RTCGeometryTy* geometry) const { rtcReleaseGeometry(geometry); }
  };

  EmbreeErrors errors_;  // outlives the device, which reports into it
  // x y z per vertex plus one float: Embree loads vertices 16 bytes at a time.
  std::vector<float> vertices_;
  std::unique_ptr<RTCDeviceTy, DeviceDeleter> device_;
  std::unique_ptr<RTCSceneTy, SceneDeleter> scene_;
  std::unique_ptr<RTCGeometryTy, GeometryDeleter> mesh_;  // null for an empty mesh
};

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_EMBREE_SCENE_H_

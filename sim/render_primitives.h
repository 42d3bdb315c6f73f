// Internals of the depth renderer (render.h) that do not touch Embree: pixel
// rectangles, projected bounds, the mesh's tile coverage, the analytic ray casts of
// the primitives, the render thread pool and the denormal mode. Not public API.
//
// Every ray starts at the camera centre and has a direction whose z component is 1,
// so a ray parameter t is the z depth of the hit.
#ifndef HANDLOOP_SIM_RENDER_PRIMITIVES_H_
#define HANDLOOP_SIM_RENDER_PRIMITIVES_H_

#include <Eigen/Core>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "sim/camera.h"
#include "sim/render.h"

namespace handloop::sim::internal {

// The pixels [x0, x1) x [y0, y1); empty when either range is empty.
struct PixelRect {
  int x0 = 0;
  int y0 = 0;
  int x1 = 0;
  int y1 = 0;

  bool Empty() const { return x0 >= x1 || y0 >= y1; }
  bool ContainsRow(int y) const { return y >= y0 && y < y1; }
  bool Contains(int x, int y) const { return x >= x0 && x < x1 && ContainsRow(y); }
};

PixelRect WholeImage(const CameraIntrinsics& intrinsics);
// Smallest rectangle holding both; an empty rectangle adds nothing.
PixelRect Union(const PixelRect& a, const PixelRect& b);

// Pixels whose centre rays can hit something inside the axis-aligned box [lo, hi]
// (camera frame, mm). Conservative: the whole image when the box reaches the camera
// plane z = 0 (its projection is unbounded), empty when it lies behind the camera or
// lo > hi in any axis (an empty box).
PixelRect ProjectedBounds(const CameraIntrinsics& intrinsics, const Eigen::Vector3d& lo,
                          const Eigen::Vector3d& hi);

// Which tiles of a fixed tile grid (tile (0, 0) at pixel (0, 0)) may hold a pixel
// whose centre ray hits a triangle mesh. The triangles are grouped once, by
// topology alone, into small connected patches; a tile is marked when it holds a
// pixel centre inside the projected 2D bounding box of some patch. A patch stays
// compact under any deformation, so this marks little more than the silhouette at
// a fraction of the cost of bounding every triangle.
class TileCoverage {
 public:
  // indices: 3 per triangle, each < num_vertices. Tile sizes are powers of two.
  // Images up to 2^24 pixels a side (float pixel coordinates stay exact).
  TileCoverage(const CameraIntrinsics& intrinsics, int tile_width, int tile_height,
               const std::vector<unsigned>& indices, int num_vertices);

  // Marks the tiles of the mesh with these vertices (x y z floats per vertex,
  // camera frame). Returns false, marking nothing, when a vertex lies too near or
  // behind the camera plane for its projection to bound anything.
  bool MarkMesh(const float* vertices);
  // Marks every tile meeting `rect` (the fallback when MarkMesh fails).
  void MarkRect(const PixelRect& rect);

  bool Covered(int tile_x, int tile_y) const {
    return marked_[static_cast<size_t>(tile_y) * tiles_x_ + tile_x] != 0;
  }
  // Pixels of the marked tiles, clipped to the image; empty when none is marked.
  const PixelRect& bounds() const { return bounds_; }
  int num_patches() const { return static_cast<int>(patch_starts_.size()) - 1; }

 private:
  void Clear();
  void MarkTiles(int tx0, int ty0, int tx1, int ty1);  // inclusive tile range

  CameraIntrinsics intrinsics_;
  int tile_width_shift_, tile_height_shift_;
  int tiles_x_, tiles_y_;
  std::vector<std::uint8_t> marked_;  // one byte per tile
  // Patch p uses the vertices patch_vertices_[patch_starts_[p] .. patch_starts_[p+1]).
  std::vector<int> patch_starts_;
  std::vector<unsigned> patch_vertices_;
  int num_vertices_;
  // Per vertex (u - margin, v - margin, -(u + margin), -(v + margin)) of its
  // projection, so one SSE min over a patch's vertices gives its box. Reused.
  std::vector<float> projected_;
  int marked_x0_ = 0, marked_y0_ = 0, marked_x1_ = -1, marked_y1_ = -1;  // inclusive tiles
  PixelRect bounds_;
};

// Throws std::invalid_argument naming primitive `index` and the problem when its
// parameters are non-finite or degenerate (zero normal, radius <= 0, rotation not
// orthonormal, ...).
void ValidatePrimitive(const Primitive& primitive, int index);

// A validated primitive with the per-ray invariants precomputed, intersected in
// double precision.
class PreparedPrimitive {
 public:
  explicit PreparedPrimitive(const Primitive& primitive);

  // Ray parameter of the first surface point with t > 0 along `direction` from the
  // camera centre, or +infinity. A camera inside a closed shape sees its inside.
  double Intersect(const Eigen::Vector3d& direction) const;
  // Intersect for the rays (ray_x[i], ray_y, 1), i < count, of one image row: where
  // the hit is strictly nearer than nearest[i], stores it there and sets
  // which[i] = id. Planes take a tight loop; this is where a background costs.
  void IntersectSpan(const double* ray_x, double ray_y, int count, int id, double* nearest,
                     int* which) const;
  // Unit surface normal at the hit `point` (= t * direction), turned to face the
  // camera.
  Eigen::Vector3d Normal(const Eigen::Vector3d& point, const Eigen::Vector3d& direction) const;
  // Pixels whose rays can hit the primitive (whole image for planes).
  PixelRect Bounds(const CameraIntrinsics& intrinsics) const;

  std::uint8_t object_id() const { return primitive_.object_id; }

 private:
  double IntersectBox(const Eigen::Vector3d& direction) const;
  double IntersectCapsule(const Eigen::Vector3d& direction) const;

  Primitive primitive_;  // normal normalized
  // kPlane: dot(normal, center). kSphere: |center|^2 - radius^2.
  double offset_ = 0.0;
  // kBox: the camera centre in box coordinates.
  Eigen::Vector3d box_origin_ = Eigen::Vector3d::Zero();
  // kCapsule: unit axis from center to end and segment length (0: a sphere).
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();
  double length_ = 0.0;
};

// Embree traverses much slower on denormals, so every tracing thread flushes them
// (FTZ and DAZ). This sets the calling thread's mode for one scope, then restores it.
class ScopedFlushDenormals {
 public:
  ScopedFlushDenormals();
  ~ScopedFlushDenormals();
  ScopedFlushDenormals(const ScopedFlushDenormals&) = delete;
  ScopedFlushDenormals& operator=(const ScopedFlushDenormals&) = delete;

 private:
  unsigned saved_csr_;
};

// Persistent render threads, started once. Run() calls job(k) for every k in
// [0, size), job(0) on the calling thread, and returns when all have finished; the
// first exception a job threw is rethrown by Run(). The worker threads flush
// denormals for their whole life.
class RenderThreadPool {
 public:
  RenderThreadPool(int size, std::function<void(int)> job);
  ~RenderThreadPool();
  RenderThreadPool(const RenderThreadPool&) = delete;
  RenderThreadPool& operator=(const RenderThreadPool&) = delete;

  void Run();

 private:
  void WorkerLoop(int worker);
  void Stop();

  std::function<void(int)> job_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  std::uint64_t generation_ = 0;  // bumped by every Run
  int running_ = 0;               // workers still busy with this generation
  bool stopping_ = false;
  std::exception_ptr worker_error_;
};

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_RENDER_PRIMITIVES_H_

// Which pixels the depth renderer (sim/render.h) has to look at: pixel rectangles,
// the projected bounds of boxes and the tiles a triangle mesh's projection may
// cover. Internal to the renderer, not public API.
#ifndef HANDLOOP_SIM_INTERNAL_TILE_COVERAGE_H_
#define HANDLOOP_SIM_INTERNAL_TILE_COVERAGE_H_

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/camera.h"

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

// Image points [x0, x1] x [y0, y1] in continuous pixel coordinates, not clipped to
// the image: where DepthRenderer::TraceRays may cast rays. Empty by default.
struct PointRect {
  double x0 = 0.0;
  double y0 = 0.0;
  double x1 = -1.0;
  double y1 = -1.0;

  bool Contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

// Image points whose rays can hit something inside the box [lo, hi], as
// ProjectedBounds but unclipped: everything when the box reaches the camera plane,
// empty when it lies behind the camera or is empty.
PointRect ProjectedPointBounds(const CameraIntrinsics& intrinsics, const Eigen::Vector3d& lo,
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

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_TILE_COVERAGE_H_

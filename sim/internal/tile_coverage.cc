#include "sim/internal/tile_coverage.h"

#include <emmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace handloop::sim::internal {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Pixels within this distance of a projected box or patch still count as inside: it
// absorbs the rounding of the float ray directions Embree traces (a few extra rays).
constexpr double kBoundsMarginPixels = 0.01;

// Boxes reaching closer than this to the camera plane project to the whole image.
constexpr double kMinProjectableDepth = 1e-6;

int Log2(int power_of_two) {
  int shift = 0;
  while ((1 << shift) < power_of_two) ++shift;
  if ((1 << shift) != power_of_two) throw std::invalid_argument("tile size must be a power of 2");
  return shift;
}

// The hull of the box's projected corners, grown by kBoundsMarginPixels. Returns
// false when the box is empty or behind the camera; *unbounded when it reaches the
// camera plane (its projection is unbounded).
bool ProjectBox(const CameraIntrinsics& intrinsics, const Eigen::Vector3d& lo,
                const Eigen::Vector3d& hi, bool* unbounded, double* u_min, double* v_min,
                double* u_max, double* v_max) {
  *unbounded = false;
  // `!(lo <= hi)` also rejects NaN bounds.
  if (!(lo.x() <= hi.x() && lo.y() <= hi.y() && lo.z() <= hi.z())) return false;
  if (hi.z() <= 0.0) return false;  // hits need t = z > 0
  if (lo.z() < kMinProjectableDepth || !lo.allFinite() || !hi.allFinite()) {
    *unbounded = true;
    return true;
  }
  // A box in front of the camera projects into the hull of its projected corners.
  *u_min = *v_min = kInfinity;
  *u_max = *v_max = -kInfinity;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d point((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                                (corner & 4) ? hi.z() : lo.z());
    const Eigen::Vector2d pixel = intrinsics.Project(point);
    *u_min = std::min(*u_min, pixel.x());
    *u_max = std::max(*u_max, pixel.x());
    *v_min = std::min(*v_min, pixel.y());
    *v_max = std::max(*v_max, pixel.y());
  }
  *u_min -= kBoundsMarginPixels;
  *v_min -= kBoundsMarginPixels;
  *u_max += kBoundsMarginPixels;
  *v_max += kBoundsMarginPixels;
  return true;
}

}  // namespace

PixelRect WholeImage(const CameraIntrinsics& intrinsics) {
  return {0, 0, intrinsics.width, intrinsics.height};
}

PixelRect Union(const PixelRect& a, const PixelRect& b) {
  if (a.Empty()) return b;
  if (b.Empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

PixelRect ProjectedBounds(const CameraIntrinsics& intrinsics, const Eigen::Vector3d& lo,
                          const Eigen::Vector3d& hi) {
  bool unbounded;
  double u_min, v_min, u_max, v_max;
  if (!ProjectBox(intrinsics, lo, hi, &unbounded, &u_min, &v_min, &u_max, &v_max)) return {};
  if (unbounded) return WholeImage(intrinsics);
  // Pixel centres sit at integer coordinates; clamp in double before converting so
  // far off-screen boxes cannot overflow an int.
  const auto first = [](double coordinate, int size) {
    return static_cast<int>(std::clamp(std::ceil(coordinate), 0.0, static_cast<double>(size)));
  };
  const auto end = [](double coordinate, int size) {
    return static_cast<int>(
        std::clamp(std::floor(coordinate) + 1.0, 0.0, static_cast<double>(size)));
  };
  return {first(u_min, intrinsics.width), first(v_min, intrinsics.height),
          end(u_max, intrinsics.width), end(v_max, intrinsics.height)};
}

PointRect ProjectedPointBounds(const CameraIntrinsics& intrinsics, const Eigen::Vector3d& lo,
                               const Eigen::Vector3d& hi) {
  bool unbounded;
  double u_min, v_min, u_max, v_max;
  if (!ProjectBox(intrinsics, lo, hi, &unbounded, &u_min, &v_min, &u_max, &v_max)) return {};
  if (unbounded) return {-kInfinity, -kInfinity, kInfinity, kInfinity};
  return {u_min, v_min, u_max, v_max};
}

TileCoverage::TileCoverage(const CameraIntrinsics& intrinsics, int tile_width, int tile_height,
                           const std::vector<unsigned>& indices, int num_vertices)
    : intrinsics_(intrinsics),
      tile_width_shift_(Log2(tile_width)),
      tile_height_shift_(Log2(tile_height)),
      tiles_x_((intrinsics.width + tile_width - 1) / tile_width),
      tiles_y_((intrinsics.height + tile_height - 1) / tile_height),
      marked_(static_cast<size_t>(tiles_x_) * tiles_y_, 0),
      num_vertices_(num_vertices),
      projected_(4 * static_cast<size_t>(num_vertices)) {
  const int num_triangles = static_cast<int>(indices.size() / 3);
  // Triangles around each vertex (CSR).
  std::vector<int> first_around(num_vertices + 1, 0);
  for (unsigned vertex : indices) ++first_around[vertex + 1];
  for (int v = 0; v < num_vertices; ++v) first_around[v + 1] += first_around[v];
  std::vector<int> around(indices.size());
  std::vector<int> filled(first_around.begin(), first_around.end() - 1);
  for (size_t i = 0; i < indices.size(); ++i) {
    around[filled[indices[i]]++] = static_cast<int>(i / 3);
  }
  // Greedy breadth-first growth from the lowest unassigned triangle, through shared
  // vertices, up to kPatchTriangles: deterministic and topology-only.
  constexpr int kPatchTriangles = 16;
  std::vector<std::uint8_t> assigned(num_triangles, 0);
  std::vector<int> queue;
  std::vector<unsigned> patch;
  patch_starts_.push_back(0);
  for (int seed = 0; seed < num_triangles; ++seed) {
    if (assigned[seed]) continue;
    queue.assign(1, seed);
    patch.clear();
    int size = 0;
    for (size_t head = 0; head < queue.size() && size < kPatchTriangles; ++head) {
      const int triangle = queue[head];
      if (assigned[triangle]) continue;
      assigned[triangle] = 1;
      ++size;
      for (int corner = 0; corner < 3; ++corner) {
        const unsigned vertex = indices[3 * triangle + corner];
        patch.push_back(vertex);
        for (int k = first_around[vertex]; k < first_around[vertex + 1]; ++k) {
          if (!assigned[around[k]]) queue.push_back(around[k]);
        }
      }
    }
    std::sort(patch.begin(), patch.end());
    patch.erase(std::unique(patch.begin(), patch.end()), patch.end());
    patch_vertices_.insert(patch_vertices_.end(), patch.begin(), patch.end());
    patch_starts_.push_back(static_cast<int>(patch_vertices_.size()));
  }
}

void TileCoverage::Clear() {
  std::fill(marked_.begin(), marked_.end(), 0);
  marked_x0_ = tiles_x_;
  marked_y0_ = tiles_y_;
  marked_x1_ = -1;
  marked_y1_ = -1;
  bounds_ = {};
}

void TileCoverage::MarkTiles(int tx0, int ty0, int tx1, int ty1) {
  for (int ty = ty0; ty <= ty1; ++ty) {
    std::uint8_t* row = &marked_[static_cast<size_t>(ty) * tiles_x_];
    std::fill(row + tx0, row + tx1 + 1, 1);
  }
  marked_x0_ = std::min(marked_x0_, tx0);
  marked_y0_ = std::min(marked_y0_, ty0);
  marked_x1_ = std::max(marked_x1_, tx1);
  marked_y1_ = std::max(marked_y1_, ty1);
  bounds_ = {marked_x0_ << tile_width_shift_, marked_y0_ << tile_height_shift_,
             std::min((marked_x1_ + 1) << tile_width_shift_, intrinsics_.width),
             std::min((marked_y1_ + 1) << tile_height_shift_, intrinsics_.height)};
}

void TileCoverage::MarkRect(const PixelRect& rect) {
  Clear();
  if (!rect.Empty()) {
    MarkTiles(rect.x0 >> tile_width_shift_, rect.y0 >> tile_height_shift_,
              (rect.x1 - 1) >> tile_width_shift_, (rect.y1 - 1) >> tile_height_shift_);
  }
}

bool TileCoverage::MarkMesh(const float* vertices) {
  Clear();
  const float fx = static_cast<float>(intrinsics_.fx), fy = static_cast<float>(intrinsics_.fy);
  const float cx = static_cast<float>(intrinsics_.cx), cy = static_cast<float>(intrinsics_.cy);
  const float margin = static_cast<float>(kBoundsMarginPixels);
  // Unreferenced vertices near the camera make this fail needlessly; acceptable.
  bool projectable = true;
  float* out = projected_.data();
  int i = 0;
  {
    // Four vertices at a time, with the scalar loop's steps (same bits).
    const __m128 fx4 = _mm_set1_ps(fx), fy4 = _mm_set1_ps(fy);
    const __m128 cx4 = _mm_set1_ps(cx), cy4 = _mm_set1_ps(cy);
    const __m128 margin4 = _mm_set1_ps(margin), one = _mm_set1_ps(1.f);
    const __m128 min_depth = _mm_set1_ps(static_cast<float>(kMinProjectableDepth));
    const __m128 sign = _mm_set1_ps(-0.f);
    int too_near = 0;
    for (; i + 4 <= num_vertices_; i += 4, out += 16) {
      const float* p = vertices + 3 * static_cast<size_t>(i);
      // x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3, deinterleaved.
      const __m128 a = _mm_loadu_ps(p), b = _mm_loadu_ps(p + 4), c = _mm_loadu_ps(p + 8);
      const __m128 x =
          _mm_shuffle_ps(a, _mm_shuffle_ps(b, c, _MM_SHUFFLE(1, 1, 2, 2)), _MM_SHUFFLE(2, 0, 3, 0));
      const __m128 y =
          _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(0, 0, 1, 1)),
                         _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 2, 3, 3)), _MM_SHUFFLE(2, 0, 2, 0));
      const __m128 z =
          _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 1, 2, 2)),
                         _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 0, 0)), _MM_SHUFFLE(2, 0, 2, 0));
      too_near |= _mm_movemask_ps(_mm_cmplt_ps(z, min_depth));  // NaN z passes
      const __m128 inverse_z = _mm_div_ps(one, z);
      const __m128 u = _mm_add_ps(_mm_mul_ps(_mm_mul_ps(fx4, x), inverse_z), cx4);
      const __m128 v = _mm_add_ps(_mm_mul_ps(_mm_mul_ps(fy4, y), inverse_z), cy4);
      __m128 row0 = _mm_sub_ps(u, margin4), row1 = _mm_sub_ps(v, margin4);
      __m128 row2 = _mm_xor_ps(_mm_add_ps(u, margin4), sign);
      __m128 row3 = _mm_xor_ps(_mm_add_ps(v, margin4), sign);
      _MM_TRANSPOSE4_PS(row0, row1, row2, row3);
      _mm_storeu_ps(out, row0);
      _mm_storeu_ps(out + 4, row1);
      _mm_storeu_ps(out + 8, row2);
      _mm_storeu_ps(out + 12, row3);
    }
    projectable = too_near == 0;
  }
  for (; i < num_vertices_; ++i, out += 4) {
    const float* p = vertices + 3 * static_cast<size_t>(i);
    projectable &= !(p[2] < static_cast<float>(kMinProjectableDepth));  // NaN z passes
    const float inverse_z = 1.f / p[2];
    const float u = fx * p[0] * inverse_z + cx;
    const float v = fy * p[1] * inverse_z + cy;
    out[0] = u - margin;
    out[1] = v - margin;
    out[2] = -(u + margin);
    out[3] = -(v + margin);
  }
  if (!projectable) return false;

  const float width = static_cast<float>(intrinsics_.width);
  const float height = static_cast<float>(intrinsics_.height);
  // Clamp to just outside the image so the int conversions stay in range.
  const __m128 clamp_low = _mm_setr_ps(-1.f, -1.f, -width, -height);
  const __m128 clamp_high = _mm_setr_ps(width, height, 1.f, 1.f);
  const __m128 start = _mm_set1_ps(std::numeric_limits<float>::infinity());
  alignas(16) std::int32_t ceiling[4];
  for (size_t patch = 0; patch + 1 < patch_starts_.size(); ++patch) {
    // _mm_min_ps keeps its second operand when the first is NaN: a NaN vertex is
    // ignored, which is safe because Embree never hits its triangles either.
    // Two chains, to overlap the min latencies.
    __m128 box = start, other = start;
    int k = patch_starts_[patch];
    const int end = patch_starts_[patch + 1];
    for (; k + 2 <= end; k += 2) {
      box = _mm_min_ps(_mm_loadu_ps(&projected_[4 * static_cast<size_t>(patch_vertices_[k])]), box);
      other = _mm_min_ps(_mm_loadu_ps(&projected_[4 * static_cast<size_t>(patch_vertices_[k + 1])]),
                         other);
    }
    if (k < end) {
      box = _mm_min_ps(_mm_loadu_ps(&projected_[4 * static_cast<size_t>(patch_vertices_[k])]), box);
    }
    box = _mm_min_ps(box, other);
    box = _mm_min_ps(_mm_max_ps(box, clamp_low), clamp_high);
    // ceil of all four lanes; px1 = floor(u_max + margin) = -ceil(-(u_max + margin)).
    const __m128i truncated = _mm_cvttps_epi32(box);
    const __m128 below = _mm_cmplt_ps(_mm_cvtepi32_ps(truncated), box);
    _mm_store_si128(reinterpret_cast<__m128i*>(ceiling),
                    _mm_sub_epi32(truncated, _mm_castps_si128(below)));
    const int px0 = std::max(ceiling[0], 0), py0 = std::max(ceiling[1], 0);
    const int px1 = std::min(-ceiling[2], intrinsics_.width - 1);
    const int py1 = std::min(-ceiling[3], intrinsics_.height - 1);
    if (px0 > px1 || py0 > py1) continue;  // no pixel centre inside, or off the image
    MarkTiles(px0 >> tile_width_shift_, py0 >> tile_height_shift_, px1 >> tile_width_shift_,
              py1 >> tile_height_shift_);
  }
  return true;
}

}  // namespace handloop::sim::internal

// Internals of the depth renderer (render.h): pixel rectangles, projected bounds and
// the analytic ray casts of its primitives. Not part of the public API.
//
// Every ray starts at the camera centre and has a direction whose z component is 1,
// so a ray parameter t is the z depth of the hit.
#ifndef HANDLOOP_SIM_RENDER_PRIMITIVES_H_
#define HANDLOOP_SIM_RENDER_PRIMITIVES_H_

#include <Eigen/Core>
#include <cstdint>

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

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_RENDER_PRIMITIVES_H_

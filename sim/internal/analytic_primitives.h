// The depth renderer's analytic primitives (sim/render.h): parameter checks and
// plane, sphere, box and capsule ray casts in double precision. Internal to the
// renderer, not public API.
//
// Every ray starts at the camera centre and has a direction whose z component is 1,
// so a ray parameter t is the z depth of the hit.
#ifndef HANDLOOP_SIM_INTERNAL_ANALYTIC_PRIMITIVES_H_
#define HANDLOOP_SIM_INTERNAL_ANALYTIC_PRIMITIVES_H_

#include <Eigen/Core>
#include <cstdint>

#include "sim/camera.h"
#include "sim/internal/tile_coverage.h"
#include "sim/render.h"

namespace handloop::sim::internal {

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

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_ANALYTIC_PRIMITIVES_H_

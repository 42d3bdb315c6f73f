// The depth renderer's analytic primitives (sim/render.h): parameter checks and
// plane, sphere, box and capsule ray casts. Internal to the renderer, not public API.
//
// Every ray starts at the camera centre and has a direction whose z component is 1,
// so a ray parameter t is the z depth of the hit. Spheres, boxes and capsules are
// intersected in double precision; planes, which cover whole images, take a float
// division of a double denominator (depth within 1.5 float ulps, 1e-4 mm at 1 m).
#ifndef HANDLOOP_SIM_INTERNAL_ANALYTIC_PRIMITIVES_H_
#define HANDLOOP_SIM_INTERNAL_ANALYTIC_PRIMITIVES_H_

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>

#include "sim/camera.h"
#include "sim/internal/tile_coverage.h"
#include "sim/render.h"

namespace handloop::sim::internal {

// Throws std::invalid_argument naming primitive `index` and the problem when its
// parameters are non-finite or degenerate (zero normal, radius <= 0, rotation not
// orthonormal, ...).
void ValidatePrimitive(const Primitive& primitive, int index);

// A validated primitive with the per-ray invariants precomputed.
class PreparedPrimitive {
 public:
  explicit PreparedPrimitive(const Primitive& primitive);

  // Ray parameter of the first surface point with t > 0 along `direction` from the
  // camera centre, or +infinity. A camera inside a closed shape sees its inside.
  // For planes it is PlaneDepth's.
  double Intersect(const Eigen::Vector3d& direction) const;
  // Intersect for the rays (ray_x[i], ray_y, 1), i < count, of one image row: where
  // the hit is nearer than nearest[i], or as near and id < which[i], stores it there
  // and sets which[i] = id. (Ids are ranks: the mesh's -1 always wins ties.)
  void IntersectSpan(const double* ray_x, double ray_y, int count, int id, double* nearest,
                     int* which) const;
  // Unit surface normal at the hit `point` (= t * direction), turned to face the
  // camera.
  Eigen::Vector3d Normal(const Eigen::Vector3d& point, const Eigen::Vector3d& direction) const;
  // Pixels whose rays can hit the primitive (whole image for planes).
  PixelRect Bounds(const CameraIntrinsics& intrinsics) const;
  // Image points, unclipped, whose rays can hit the primitive (all for planes).
  PointRect PointBounds(const CameraIntrinsics& intrinsics) const;

  std::uint8_t object_id() const { return primitive_.object_id; }
  bool is_plane() const { return primitive_.type == Primitive::Type::kPlane; }

  // The plane fast path; Render and TraceRays both follow it (also in SIMD), so a
  // ray gives the same bits either way. Only for planes. The denominator
  // n . (ray_x, ray_y, 1) is PlaneDenominator(ray_x, PlaneRowTerm(ray_y)).
  const Eigen::Vector3d& plane_normal() const { return primitive_.normal; }  // unit
  float plane_offset() const { return plane_offset_; }
  double PlaneRowTerm(double ray_y) const {
    return primitive_.normal.y() * ray_y + primitive_.normal.z();
  }
  float PlaneDenominator(double ray_x, double row_term) const {
    return static_cast<float>(primitive_.normal.x() * ray_x + row_term);
  }
  // z depth of the hit, +infinity when the ray is parallel, the hit behind the
  // camera or beyond float range.
  float PlaneDepth(float denominator) const {
    const float t = plane_offset_ / denominator;
    return t > 0.f && t < std::numeric_limits<float>::infinity()
               ? t
               : std::numeric_limits<float>::infinity();
  }
  // cos of the incidence angle, given 1 / |(ray_x, ray_y, 1)|: the unit normal's
  // |n . direction| / |direction|, whichever side faces the camera.
  static float PlaneCosIncidence(float denominator, float inverse_ray_norm) {
    const float cosine = std::fabs(denominator) * inverse_ray_norm;
    return cosine < 1.f ? cosine : 1.f;
  }

 private:
  // Axis-aligned bounds of the shape (infinite for planes).
  void BoundingBox(Eigen::Vector3d* lo, Eigen::Vector3d* hi) const;
  double IntersectBox(const Eigen::Vector3d& direction) const;
  double IntersectCapsule(const Eigen::Vector3d& direction) const;

  Primitive primitive_;  // normal normalized
  // kPlane: dot(normal, center). kSphere: |center|^2 - radius^2.
  double offset_ = 0.0;
  float plane_offset_ = 0.f;  // kPlane: offset_ rounded
  // kBox: the camera centre in box coordinates.
  Eigen::Vector3d box_origin_ = Eigen::Vector3d::Zero();
  // kCapsule: unit axis from center to end and segment length (0: a sphere).
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();
  double length_ = 0.0;
};

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_ANALYTIC_PRIMITIVES_H_

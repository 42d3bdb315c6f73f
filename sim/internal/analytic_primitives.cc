#include "sim/internal/analytic_primitives.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace handloop::sim::internal {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The closed ray parameter range [enter, exit] inside a convex shape; empty when
// enter > exit.
struct Interval {
  double enter = kInfinity;
  double exit = -kInfinity;

  bool Empty() const { return enter > exit; }
};

constexpr Interval kEverything{-kInfinity, kInfinity};

Interval Intersection(const Interval& a, const Interval& b) {
  return {std::max(a.enter, b.enter), std::min(a.exit, b.exit)};
}

// Roots of a t^2 + 2 b t + c = 0 (a > 0) as an interval, in the cancellation-free
// form (Numerical Recipes 5.6).
Interval QuadraticRoots(double a, double b, double c) {
  const double discriminant = b * b - a * c;
  if (discriminant < 0.0) return {};
  const double q = -(b + std::copysign(std::sqrt(discriminant), b));
  if (q == 0.0) return {0.0, 0.0};  // b = c = 0: a double root at the origin
  const double t1 = q / a;
  const double t2 = c / q;
  return {std::min(t1, t2), std::max(t1, t2)};
}

// Ray from the origin against the ball |p - center|^2 <= radius^2, with
// center_offset = |center|^2 - radius^2.
Interval BallInterval(const Eigen::Vector3d& center, double center_offset,
                      const Eigen::Vector3d& direction) {
  return QuadraticRoots(direction.squaredNorm(), -direction.dot(center), center_offset);
}

// The visible point of a convex shape: its entry, or its exit when the camera is
// inside.
double FirstPositive(const Interval& interval) {
  if (interval.Empty()) return kInfinity;
  if (interval.enter > 0.0) return interval.enter;
  if (interval.exit > 0.0) return interval.exit;
  return kInfinity;
}

bool AllFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

[[noreturn]] void ThrowBadPrimitive(int index, const std::string& problem) {
  std::ostringstream message;
  message << "render primitive " << index << ": " << problem;
  throw std::invalid_argument(message.str());
}

}  // namespace

void ValidatePrimitive(const Primitive& primitive, int index) {
  if (primitive.object_id == kObjectNone) {
    ThrowBadPrimitive(index, "object_id 0 is reserved for 'no hit'");
  }
  if (!AllFinite(primitive.center)) ThrowBadPrimitive(index, "center is not finite");
  switch (primitive.type) {
    case Primitive::Type::kPlane:
      if (!AllFinite(primitive.normal) || primitive.normal.norm() < 1e-12) {
        ThrowBadPrimitive(index, "plane normal must be finite and non-zero");
      }
      return;
    case Primitive::Type::kSphere:
      if (!(primitive.radius > 0.0) || !std::isfinite(primitive.radius)) {
        ThrowBadPrimitive(index, "sphere radius must be finite and > 0");
      }
      return;
    case Primitive::Type::kBox: {
      if (!AllFinite(primitive.half_extents) || !(primitive.half_extents.minCoeff() > 0.0)) {
        ThrowBadPrimitive(index, "box half extents must be finite and > 0");
      }
      const Eigen::Matrix3d& rotation = primitive.rotation;
      if (!rotation.allFinite() ||
          !(rotation.transpose() * rotation).isApprox(Eigen::Matrix3d::Identity(), 1e-6)) {
        ThrowBadPrimitive(index, "box rotation must be orthonormal");
      }
      return;
    }
    case Primitive::Type::kCapsule:
      if (!AllFinite(primitive.end)) ThrowBadPrimitive(index, "capsule end is not finite");
      if (!(primitive.radius > 0.0) || !std::isfinite(primitive.radius)) {
        ThrowBadPrimitive(index, "capsule radius must be finite and > 0");
      }
      return;
  }
  ThrowBadPrimitive(index, "unknown type");
}

PreparedPrimitive::PreparedPrimitive(const Primitive& primitive) : primitive_(primitive) {
  switch (primitive_.type) {
    case Primitive::Type::kPlane:
      primitive_.normal.normalize();
      offset_ = primitive_.normal.dot(primitive_.center);
      plane_offset_ = static_cast<float>(offset_);
      break;
    case Primitive::Type::kSphere:
      offset_ = primitive_.center.squaredNorm() - primitive_.radius * primitive_.radius;
      break;
    case Primitive::Type::kBox:
      box_origin_ = -(primitive_.rotation.transpose() * primitive_.center);
      break;
    case Primitive::Type::kCapsule: {
      const Eigen::Vector3d segment = primitive_.end - primitive_.center;
      length_ = segment.norm();
      if (length_ > 0.0) axis_ = segment / length_;
      break;
    }
  }
}

double PreparedPrimitive::Intersect(const Eigen::Vector3d& direction) const {
  switch (primitive_.type) {
    case Primitive::Type::kPlane:
      // Both sides are opaque, so only a ray parallel to the plane misses. z = 1.
      return PlaneDepth(PlaneDenominator(direction.x(), PlaneRowTerm(direction.y())));
    case Primitive::Type::kSphere:
      return FirstPositive(BallInterval(primitive_.center, offset_, direction));
    case Primitive::Type::kBox:
      return IntersectBox(direction);
    case Primitive::Type::kCapsule:
      return IntersectCapsule(direction);
  }
  return kInfinity;
}

void PreparedPrimitive::IntersectSpan(const double* ray_x, double ray_y, int count, int id,
                                      double* nearest, int* which) const {
  for (int i = 0; i < count; ++i) {
    const double t = Intersect(Eigen::Vector3d(ray_x[i], ray_y, 1.0));
    if (t < nearest[i] || (t == nearest[i] && t < kInfinity && id < which[i])) {
      nearest[i] = t;
      which[i] = id;
    }
  }
}

double PreparedPrimitive::IntersectBox(const Eigen::Vector3d& direction) const {
  // Slabs in box coordinates, where the box is [-h, h]^3.
  const Eigen::Vector3d local_direction = primitive_.rotation.transpose() * direction;
  Interval inside = kEverything;
  for (int axis = 0; axis < 3; ++axis) {
    const double half = primitive_.half_extents[axis];
    const double origin = box_origin_[axis];
    const double d = local_direction[axis];
    if (d == 0.0) {
      // Parallel to this slab: inside it everywhere or nowhere (avoids 0 * inf).
      if (std::abs(origin) > half) return kInfinity;
      continue;
    }
    const double t_a = (-half - origin) / d;
    const double t_b = (half - origin) / d;
    inside = Intersection(inside, {std::min(t_a, t_b), std::max(t_a, t_b)});
  }
  return FirstPositive(inside);
}

double PreparedPrimitive::IntersectCapsule(const Eigen::Vector3d& direction) const {
  const double radius = primitive_.radius;
  const double end_offset = primitive_.center.squaredNorm() - radius * radius;
  const Interval start_ball = BallInterval(primitive_.center, end_offset, direction);
  if (length_ == 0.0) return FirstPositive(start_ball);
  const Interval end_ball =
      BallInterval(primitive_.end, primitive_.end.squaredNorm() - radius * radius, direction);

  // The body: the infinite cylinder around the axis cut by the slab between the end
  // caps. Its flat caps lie inside the balls, so the union is the capsule.
  const Eigen::Vector3d origin = -primitive_.center;  // camera centre relative to `center`
  const double direction_along = direction.dot(axis_);
  const double origin_along = origin.dot(axis_);
  const Eigen::Vector3d direction_across = direction - direction_along * axis_;
  const Eigen::Vector3d origin_across = origin - origin_along * axis_;
  const double a = direction_across.squaredNorm();
  const double c = origin_across.squaredNorm() - radius * radius;
  Interval body = kEverything;
  if (a > 0.0) {
    body = QuadraticRoots(a, direction_across.dot(origin_across), c);
  } else if (c > 0.0) {
    body = {};  // parallel to the axis, outside the cylinder
  }
  if (direction_along != 0.0) {
    const double t_a = -origin_along / direction_along;
    const double t_b = (length_ - origin_along) / direction_along;
    body = Intersection(body, {std::min(t_a, t_b), std::max(t_a, t_b)});
  } else if (origin_along < 0.0 || origin_along > length_) {
    body = {};
  }

  // The capsule is convex, so its ray interval is the hull of the parts' intervals.
  Interval capsule;
  for (const Interval& part : {start_ball, end_ball, body}) {
    if (part.Empty()) continue;
    capsule.enter = std::min(capsule.enter, part.enter);
    capsule.exit = std::max(capsule.exit, part.exit);
  }
  return FirstPositive(capsule);
}

Eigen::Vector3d PreparedPrimitive::Normal(const Eigen::Vector3d& point,
                                          const Eigen::Vector3d& direction) const {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  switch (primitive_.type) {
    case Primitive::Type::kPlane:
      normal = primitive_.normal;
      break;
    case Primitive::Type::kSphere:
      normal = (point - primitive_.center).normalized();
      break;
    case Primitive::Type::kBox: {
      // The face is the axis along which the point lies furthest out, relatively.
      const Eigen::Vector3d local = primitive_.rotation.transpose() * (point - primitive_.center);
      int face_axis = 0;
      double furthest = -1.0;
      for (int axis = 0; axis < 3; ++axis) {
        const double out = std::abs(local[axis]) / primitive_.half_extents[axis];
        if (out > furthest) {
          furthest = out;
          face_axis = axis;
        }
      }
      normal = primitive_.rotation.col(face_axis) * (local[face_axis] < 0.0 ? -1.0 : 1.0);
      break;
    }
    case Primitive::Type::kCapsule: {
      const double along = std::clamp((point - primitive_.center).dot(axis_), 0.0, length_);
      normal = (point - (primitive_.center + along * axis_)).normalized();
      break;
    }
  }
  return normal.dot(direction) > 0.0 ? Eigen::Vector3d(-normal) : normal;
}

void PreparedPrimitive::BoundingBox(Eigen::Vector3d* lo, Eigen::Vector3d* hi) const {
  const Eigen::Vector3d radius = Eigen::Vector3d::Constant(primitive_.radius);
  switch (primitive_.type) {
    case Primitive::Type::kPlane:
      *lo = Eigen::Vector3d::Constant(-kInfinity);
      *hi = Eigen::Vector3d::Constant(kInfinity);
      return;
    case Primitive::Type::kSphere:
      *lo = primitive_.center - radius;
      *hi = primitive_.center + radius;
      return;
    case Primitive::Type::kBox: {
      const Eigen::Vector3d extent = primitive_.rotation.cwiseAbs() * primitive_.half_extents;
      *lo = primitive_.center - extent;
      *hi = primitive_.center + extent;
      return;
    }
    case Primitive::Type::kCapsule:
      *lo = primitive_.center.cwiseMin(primitive_.end) - radius;
      *hi = primitive_.center.cwiseMax(primitive_.end) + radius;
      return;
  }
}

PixelRect PreparedPrimitive::Bounds(const CameraIntrinsics& intrinsics) const {
  if (is_plane()) return WholeImage(intrinsics);
  Eigen::Vector3d lo, hi;
  BoundingBox(&lo, &hi);
  return ProjectedBounds(intrinsics, lo, hi);
}

PointRect PreparedPrimitive::PointBounds(const CameraIntrinsics& intrinsics) const {
  if (is_plane()) return {-kInfinity, -kInfinity, kInfinity, kInfinity};
  Eigen::Vector3d lo, hi;
  BoundingBox(&lo, &hi);
  return ProjectedPointBounds(intrinsics, lo, hi);
}

}  // namespace handloop::sim::internal

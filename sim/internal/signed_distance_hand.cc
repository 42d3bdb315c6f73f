#include "sim/internal/signed_distance_hand.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace handloop::sim::internal {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Radii below are those of a hand with this knuckle width; every cross-section scales
// with palm_width_mm / kReferencePalmWidth so narrow hands get narrow fingers.
constexpr double kReferencePalmWidth = 85.0;

// Wrist joint to middle MCP, as a fraction of length_mm.
constexpr double kPalmLengthFraction = 0.54;

// Average-adult proportions: phalanx length ratios roughly as in anthropometric surveys
// (e.g. Buryanov and Kotiuk 2010), rounded and tuned by eye, not fitted to data.
//
// finger | length | segments, of length | radii mm: joints 0..2, tip | splay   | MCP back
// thumb  | 0.56 L | 0.44 0.31 0.25      | 12.0 10.0 9.2 8.4          | below   | -
// index  | 0.92 F | 0.50 0.28 0.22      |  9.5  8.6 7.7 7.2          |  7 deg  | 0.020 L
// middle | 1.00 F | 0.50 0.29 0.21      |  9.8  8.9 7.9 7.4          |  0 deg  | 0
// ring   | 0.95 F | 0.49 0.29 0.22      |  9.2  8.3 7.4 6.9          | -7 deg  | 0.025 L
// pinky  | 0.80 F | 0.47 0.27 0.26      |  8.2  7.3 6.6 6.1          | -15 deg | 0.060 L
//
// L is length_mm; F is the middle finger length (middle MCP to tip surface) that puts the
// middle tip at L from the wrist. Each length is then scaled by the finger's
// finger_length_ratio, so with middle_length_ratio != 1 the middle tip is no longer at L.
// A finger's length runs from its first joint (CMC for the thumb) to its tip surface;
// the last segment ends there. Radii are at finger_thickness 1 and kReferencePalmWidth;
// the tip radius is that of the rounded end. Splay turns a straight finger from -y
// toward the thumb; "MCP back" moves the knuckle toward the wrist, so the knuckles form
// the usual arc.
struct FingerProportions {
  double length;
  std::array<double, 3> segments;
  std::array<double, 4> radii;
  double splay_degrees;
  double knuckle_back;
};

constexpr std::array<FingerProportions, kNumFingers> kProportions = {{
    {0.56, {0.44, 0.31, 0.25}, {12.0, 10.0, 9.2, 8.4}, 0.0, 0.0},
    {0.92, {0.50, 0.28, 0.22}, {9.5, 8.6, 7.7, 7.2}, 7.0, 0.020},
    {1.00, {0.50, 0.29, 0.21}, {9.8, 8.9, 7.9, 7.4}, 0.0, 0.0},
    {0.95, {0.49, 0.29, 0.22}, {9.2, 8.3, 7.4, 6.9}, -7.0, 0.025},
    {0.80, {0.47, 0.27, 0.26}, {8.2, 7.3, 6.6, 6.1}, -15.0, 0.060},
}};

// The rest thumb: its CMC sits on the thumb side of the palm base, a little toward the
// palm; the metacarpal and the phalanges point away from the index finger (angles from
// -y toward +x) and tilt toward the palm normal (-z), which keeps the thumb clear of the
// palm in a frontal view.
constexpr double kThumbCmcX = 0.25;   // of palm_width_mm
constexpr double kThumbCmcY = -0.13;  // of length_mm
constexpr double kThumbCmcZ = -0.07;  // of palm_width_mm
constexpr double kThumbMetacarpalAngle = 47.0;
constexpr double kThumbMetacarpalTilt = 12.0;
constexpr double kThumbPhalanxAngle = 52.0;
constexpr double kThumbPhalanxTilt = 6.0;

// Palm and forearm cross-sections at kReferencePalmWidth, millimetres.
// The palm is 31 mm thick at the wrist, 28 mm in its centre and 22 mm at the knuckles
// (twice core half-thickness plus rounding); the forearm widens from the wrist to its
// full size at kForearmFullAt of length_mm beyond it.
constexpr double kPalmRounding = 10.5;
constexpr double kWristCoreHalfThickness = 5.0;
constexpr double kPalmCoreHalfThickness = 3.5;
constexpr double kKnuckleCoreHalfThickness = 0.5;
constexpr double kPalmBaseHalfWidth = 28.0;  // surface, at the wrist joint
constexpr double kForearmWristHalfWidth = 26.5;
constexpr double kForearmWristHalfThickness = 17.0;
constexpr double kForearmFullHalfWidth = 30.5;
constexpr double kForearmFullHalfThickness = 21.5;
constexpr double kForearmFullAt = 0.65;
constexpr double kForearmRounding = 5.0;
constexpr double kForearmOverlap = 0.06;  // the stub starts inside the palm base

// Blend radii at kReferencePalmWidth, millimetres.
constexpr double kKnuckleBlend = 4.5;
constexpr double kThenarBlend = 10.0;
constexpr double kWristBlend = 10.0;
constexpr double kJointBlend = 1.5;

double Mix(double a, double b, double t) { return a + (b - a) * t; }

double Sign(double value) { return value > 0.0 ? 1.0 : (value < 0.0 ? -1.0 : 0.0); }

Eigen::Vector3d Direction(double angle_degrees, double tilt_degrees) {
  const double angle = angle_degrees * kPi / 180.0;
  const double tilt = tilt_degrees * kPi / 180.0;
  return {std::sin(angle) * std::cos(tilt), -std::cos(angle) * std::cos(tilt), -std::sin(tilt)};
}

// Signed distance to a polygon in the plane (Inigo Quilez's winding-free form).
template <size_t N>
double PolygonDistance(const std::array<Eigen::Vector2d, N>& vertices, const Eigen::Vector2d& p) {
  double squared = (p - vertices[0]).squaredNorm();
  double sign = 1.0;
  for (size_t i = 0, j = N - 1; i < N; j = i, ++i) {
    const Eigen::Vector2d edge = vertices[j] - vertices[i];
    const Eigen::Vector2d to_point = p - vertices[i];
    const double along = std::clamp(to_point.dot(edge) / edge.squaredNorm(), 0.0, 1.0);
    squared = std::min(squared, (to_point - edge * along).squaredNorm());
    const bool above_i = p.y() >= vertices[i].y();
    const bool below_j = p.y() < vertices[j].y();
    const bool left = edge.x() * to_point.y() > edge.y() * to_point.x();
    if ((above_i && below_j && left) || (!above_i && !below_j && !left)) sign = -sign;
  }
  return sign * std::sqrt(squared);
}

// Rounded extrusion: a planar region with signed distance planar_distance, thickened to
// |z| <= half_thickness; combine with "- rounding" for round rims.
double Extrude(double planar_distance, double z_distance) {
  const double inside = std::min(std::max(planar_distance, z_distance), 0.0);
  return inside + std::hypot(std::max(planar_distance, 0.0), std::max(z_distance, 0.0));
}

// A cone's radii must differ by less than its length, or one end sphere swallows it.
RoundCone MakeCone(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double start_radius,
                   double end_radius) {
  const double max_difference = 0.9 * (end - start).norm();
  end_radius = std::clamp(end_radius, start_radius - max_difference, start_radius + max_difference);
  return {start, end, start_radius, end_radius};
}

}  // namespace

double RoundConeDistance(const RoundCone& cone, const Eigen::Vector3d& point) {
  // Inigo Quilez's exact round cone: the nearest feature is one of the two end spheres
  // or the cone tangent to both.
  const Eigen::Vector3d axis = cone.end - cone.start;
  const double length_squared = axis.squaredNorm();
  const double radius_difference = cone.start_radius - cone.end_radius;
  const double slant_squared = length_squared - radius_difference * radius_difference;
  const double inverse_length_squared = 1.0 / length_squared;

  const Eigen::Vector3d from_start = point - cone.start;
  const double along = from_start.dot(axis);
  const double beyond_end = along - length_squared;
  const double across_squared = (from_start * length_squared - axis * along).squaredNorm();
  const double along_squared = along * along * length_squared;
  const double beyond_squared = beyond_end * beyond_end * length_squared;

  const double threshold =
      Sign(radius_difference) * radius_difference * radius_difference * across_squared;
  if (Sign(beyond_end) * slant_squared * beyond_squared > threshold) {
    return std::sqrt(across_squared + beyond_squared) * inverse_length_squared - cone.end_radius;
  }
  if (Sign(along) * slant_squared * along_squared < threshold) {
    return std::sqrt(across_squared + along_squared) * inverse_length_squared - cone.start_radius;
  }
  return (std::sqrt(across_squared * slant_squared * inverse_length_squared) +
          along * radius_difference) *
             inverse_length_squared -
         cone.start_radius;
}

double SmoothStep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

double SmoothMin(double a, double b, double blend_radius) {
  const double overlap = std::max(blend_radius - std::abs(a - b), 0.0) / blend_radius;
  return std::min(a, b) - overlap * overlap * blend_radius * 0.25;
}

SignedDistanceHand::SignedDistanceHand(const HandShape& shape) {
  const double length = shape.length_mm;
  const double width = shape.palm_width_mm;
  const double size = width / kReferencePalmWidth;
  const double radius_scale = size * shape.finger_thickness;

  knuckle_blend_ = kKnuckleBlend * size;
  thenar_blend_ = kThenarBlend * size;
  wrist_blend_ = kWristBlend * size;
  joint_blend_ = kJointBlend * size;

  joints_.fill(Eigen::Vector3d::Zero());  // the wrist is the origin, at the palm base centre

  // Knuckles: the outer surfaces of the index and pinky MCPs span palm_width_mm. The
  // smooth union swells where palm and finger surfaces meet by a quarter blend radius.
  const double swell = knuckle_blend_ * 0.25;
  const double index_knuckle_x = width / 2 - kProportions[kIndex].radii[0] * radius_scale - swell;
  const double pinky_knuckle_x =
      -(width / 2 - kProportions[kPinky].radii[0] * radius_scale - swell);
  const double knuckle_spacing = (index_knuckle_x - pinky_knuckle_x) / 3.0;
  const double middle_knuckle_y = -kPalmLengthFraction * length;

  // Middle finger length F that puts the middle tip at length_mm from the wrist.
  const Eigen::Vector3d middle_knuckle(index_knuckle_x - knuckle_spacing, middle_knuckle_y, 0.0);
  const Eigen::Vector3d middle_direction = Direction(kProportions[kMiddle].splay_degrees, 0.0);
  const double along = middle_knuckle.dot(middle_direction);
  const double middle_finger_length =
      -along + std::sqrt(along * along - middle_knuckle.squaredNorm() + length * length);

  for (int finger = 0; finger < kNumFingers; ++finger) {
    const FingerProportions& proportions = kProportions[finger];
    const double ratio = shape.finger_length_ratio[finger];
    std::array<Eigen::Vector3d, 2> directions;  // metacarpal or proximal, then the rest
    Eigen::Vector3d first_joint;
    double finger_length;
    if (finger == kThumb) {
      first_joint = {kThumbCmcX * width, kThumbCmcY * length, kThumbCmcZ * width};
      directions = {Direction(kThumbMetacarpalAngle, kThumbMetacarpalTilt),
                    Direction(kThumbPhalanxAngle, kThumbPhalanxTilt)};
      finger_length = proportions.length * length * ratio;
    } else {
      first_joint = {index_knuckle_x - (finger - kIndex) * knuckle_spacing,
                     middle_knuckle_y + proportions.knuckle_back * length, 0.0};
      const Eigen::Vector3d direction = Direction(proportions.splay_degrees, 0.0);
      directions = {direction, direction};
      finger_length = proportions.length * middle_finger_length * ratio;
    }

    std::array<double, 4> radii;
    for (int i = 0; i < 4; ++i) radii[i] = proportions.radii[i] * radius_scale;
    // The tip sphere must fit inside the last segment so the tip stays on its surface.
    const double last_segment = proportions.segments[2] * finger_length;
    radii[3] = std::min(radii[3], 0.75 * last_segment);

    const int first = FingerFirstJoint(finger);
    joints_[first] = first_joint;
    joints_[first + 1] = first_joint + directions[0] * proportions.segments[0] * finger_length;
    joints_[first + 2] =
        joints_[first + 1] + directions[1] * proportions.segments[1] * finger_length;
    const Eigen::Vector3d tip_sphere_centre =
        joints_[first + 2] + directions[1] * (last_segment - radii[3]);
    joints_[first + 3] = tip_sphere_centre + directions[1] * radii[3];

    phalanges_[3 * finger + 0] = MakeCone(joints_[first], joints_[first + 1], radii[0], radii[1]);
    phalanges_[3 * finger + 1] =
        MakeCone(joints_[first + 1], joints_[first + 2], radii[1], radii[2]);
    phalanges_[3 * finger + 2] =
        MakeCone(joints_[first + 2], tip_sphere_centre, radii[2], radii[3]);
    for (int i = 0; i < 3; ++i) joint_blend_band_[first + i] = radii[i];
  }

  palm_.rounding = kPalmRounding * size;
  palm_.wrist_half_thickness = kWristCoreHalfThickness * size;
  palm_.centre_half_thickness = kPalmCoreHalfThickness * size;
  palm_.knuckle_half_thickness = kKnuckleCoreHalfThickness * size;
  palm_.knuckle_y = middle_knuckle_y;
  const double base_half_width = kPalmBaseHalfWidth * size - palm_.rounding;
  const double knuckle_half_width = width / 2 - palm_.rounding - swell;
  palm_.outline = {Eigen::Vector2d(base_half_width, -palm_.rounding),
                   Eigen::Vector2d(knuckle_half_width, joints_[kIndexMcp].y()),
                   Eigen::Vector2d(-knuckle_half_width, joints_[kPinkyMcp].y()),
                   Eigen::Vector2d(-base_half_width, -palm_.rounding)};
  // The wrist bends over about half the palm's thickness on either side.
  joint_blend_band_[kWrist] = palm_.centre_half_thickness + palm_.rounding;

  forearm_.start_y = -kForearmOverlap * length;
  forearm_.end_y = shape.forearm_length_mm;
  forearm_.rounding = kForearmRounding * size;
  forearm_.wrist_semi_axes =
      Eigen::Vector2d(kForearmWristHalfWidth, kForearmWristHalfThickness) * size;
  forearm_.full_semi_axes =
      Eigen::Vector2d(kForearmFullHalfWidth, kForearmFullHalfThickness) * size;
  forearm_.full_y = kForearmFullAt * length;
  joints_[kForearm] = Eigen::Vector3d(0.0, forearm_.end_y, 0.0);
}

double SignedDistanceHand::PalmDistance(const Eigen::Vector3d& point) const {
  // The core thins from the wrist to the palm centre and on to the knuckles.
  constexpr double kCentre = 0.45;
  const double toward_knuckles = std::clamp(point.y() / palm_.knuckle_y, 0.0, 1.0);
  const double half_thickness = toward_knuckles < kCentre
                                    ? Mix(palm_.wrist_half_thickness, palm_.centre_half_thickness,
                                          SmoothStep(0.0, kCentre, toward_knuckles))
                                    : Mix(palm_.centre_half_thickness, palm_.knuckle_half_thickness,
                                          SmoothStep(kCentre, 1.0, toward_knuckles));
  const double planar = PolygonDistance(palm_.outline, Eigen::Vector2d(point.x(), point.y()));
  return Extrude(planar, std::abs(point.z()) - half_thickness) - palm_.rounding;
}

double SignedDistanceHand::ForearmDistance(const Eigen::Vector3d& point) const {
  // Ellipse distance in the xz cross-section by Inigo Quilez's first-order
  // approximation, exact on the ellipse and close near it.
  const double widening = std::clamp(point.y() / forearm_.full_y, 0.0, 1.0);
  const Eigen::Vector2d semi_axes =
      (forearm_.wrist_semi_axes + widening * (forearm_.full_semi_axes - forearm_.wrist_semi_axes))
          .array() -
      forearm_.rounding;
  const Eigen::Vector2d across(point.x(), point.z());
  const double scaled = across.cwiseQuotient(semi_axes).norm();
  const double scaled_twice = across.cwiseQuotient(semi_axes.cwiseProduct(semi_axes)).norm();
  const double ellipse =
      scaled_twice > 1e-12 ? scaled * (scaled - 1.0) / scaled_twice : -semi_axes.minCoeff();
  const double centre_y = 0.5 * (forearm_.start_y + forearm_.end_y);
  const double half_length = 0.5 * (forearm_.end_y - forearm_.start_y) - forearm_.rounding;
  return Extrude(ellipse, std::abs(point.y() - centre_y) - half_length) - forearm_.rounding;
}

double SignedDistanceHand::PrimitiveDistance(int primitive, const Eigen::Vector3d& point) const {
  if (primitive == kPalmPrimitive) return PalmDistance(point);
  if (primitive == kForearmPrimitive) return ForearmDistance(point);
  return RoundConeDistance(phalanges_[primitive - 2], point);
}

double SignedDistanceHand::Distance(const Eigen::Vector3d& point) const {
  // The thumb metacarpal melts into the palm (the thenar eminence) and the forearm into
  // the palm base; fingers join that body with a small fillet but never each other, so
  // the gaps between them stay open.
  double body = SmoothMin(PalmDistance(point), RoundConeDistance(phalanges_[3 * kThumb], point),
                          thenar_blend_);
  body = SmoothMin(body, ForearmDistance(point), wrist_blend_);
  double fingers = std::numeric_limits<double>::infinity();
  for (int finger = 0; finger < kNumFingers; ++finger) {
    const int first_segment = finger == kThumb ? 1 : 0;
    double distance = RoundConeDistance(phalanges_[3 * finger + first_segment], point);
    for (int segment = first_segment + 1; segment < 3; ++segment) {
      distance = SmoothMin(distance, RoundConeDistance(phalanges_[3 * finger + segment], point),
                           joint_blend_);
    }
    fingers = std::min(fingers, distance);
  }
  return SmoothMin(body, fingers, knuckle_blend_);
}

int SignedDistanceHand::PrimitiveBone(int primitive) {
  if (primitive == kPalmPrimitive) return kWrist;
  if (primitive == kForearmPrimitive) return kForearm;
  return FingerFirstJoint((primitive - 2) / 3) + (primitive - 2) % 3;
}

int SignedDistanceHand::PrimitiveFinger(int primitive) {
  return primitive < 2 ? -1 : (primitive - 2) / 3;
}

double SignedDistanceHand::ThinnestRadius() const {
  double thinnest = std::numeric_limits<double>::infinity();
  for (const RoundCone& cone : phalanges_) {
    thinnest = std::min({thinnest, cone.start_radius, cone.end_radius});
  }
  return thinnest;
}

Eigen::AlignedBox3d SignedDistanceHand::Bounds() const {
  Eigen::AlignedBox3d bounds;
  const double palm_half_thickness = palm_.wrist_half_thickness + palm_.rounding;
  for (const Eigen::Vector2d& corner : palm_.outline) {
    const Eigen::Vector3d centre(corner.x(), corner.y(), 0.0);
    const Eigen::Vector3d extent(palm_.rounding, palm_.rounding, palm_half_thickness);
    bounds.extend(centre - extent);
    bounds.extend(centre + extent);
  }
  const Eigen::Vector2d& widest = forearm_.full_semi_axes;
  bounds.extend(Eigen::Vector3d(-widest.x(), forearm_.start_y, -widest.y()));
  bounds.extend(Eigen::Vector3d(widest.x(), forearm_.end_y, widest.y()));
  for (const RoundCone& cone : phalanges_) {
    bounds.extend(Eigen::AlignedBox3d(cone.start.array() - cone.start_radius,
                                      cone.start.array() + cone.start_radius));
    bounds.extend(Eigen::AlignedBox3d(cone.end.array() - cone.end_radius,
                                      cone.end.array() + cone.end_radius));
  }
  // A smooth union reaches at most a quarter of its blend radius beyond its parts.
  const double swell = 0.25 * std::max({knuckle_blend_, thenar_blend_, wrist_blend_, joint_blend_});
  bounds.min().array() -= swell;
  bounds.max().array() += swell;
  return bounds;
}

}  // namespace handloop::sim::internal

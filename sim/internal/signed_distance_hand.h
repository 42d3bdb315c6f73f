// The procedural hand as a smooth signed-distance field, the geometry behind
// mesh_generator.h.
//
// The field is a blend of primitives, each carried by one bone: a rounded palm slab
// (the wrist's bone), an elliptic forearm stub (the forearm's bone) and one round cone
// (a capsule whose radius tapers along it) per phalanx and for the thumb metacarpal.
// The distances to the primitives also give the skin weights (hand_skin_weights.h).
// Always built for a right hand in the mesh frame of mesh_generator.h; the left hand is
// its mirror, made from the finished mesh.
#ifndef HANDLOOP_SIM_INTERNAL_SIGNED_DISTANCE_HAND_H_
#define HANDLOOP_SIM_INTERNAL_SIGNED_DISTANCE_HAND_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "sim/hand_skeleton.h"
#include "sim/mesh_generator.h"

namespace handloop::sim::internal {

// A capsule whose radius changes linearly from start to end (an exact distance).
struct RoundCone {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  double start_radius = 0.0;
  double end_radius = 0.0;
};

double RoundConeDistance(const RoundCone& cone, const Eigen::Vector3d& point);

// Polynomial smooth minimum: equals min(a, b) where they differ by more than
// blend_radius and rounds the crease between the two surfaces otherwise.
double SmoothMin(double a, double b, double blend_radius);

// Hermite step: 0 below edge0, 1 above edge1, smooth in between.
double SmoothStep(double edge0, double edge1, double x);

class SignedDistanceHand {
 public:
  // Primitives, in the order of PrimitiveDistance: the palm, the forearm, then three
  // per finger (thumb: metacarpal, proximal, distal; others: proximal, middle, distal).
  static constexpr int kPalmPrimitive = 0;
  static constexpr int kForearmPrimitive = 1;
  static constexpr int kNumPrimitives = 2 + 3 * kNumFingers;
  static int FingerPrimitive(int finger, int segment) { return 2 + 3 * finger + segment; }

  // Expects a validated shape.
  explicit SignedDistanceHand(const HandShape& shape);

  // The blended field: negative inside, about the distance to the surface near it.
  double Distance(const Eigen::Vector3d& point) const;

  // Signed distance to one primitive alone (no blending).
  double PrimitiveDistance(int primitive, const Eigen::Vector3d& point) const;

  // The joint whose bone carries a primitive, and the finger of that bone (-1 for the
  // palm and the forearm).
  static int PrimitiveBone(int primitive);
  static int PrimitiveFinger(int primitive);

  // Bind-pose joints: segment ends inside the surface, tips on the fingertip surface,
  // the wrist at the palm base centre, the forearm at the far end of the stub.
  const std::array<Eigen::Vector3d, kNumJoints>& joints() const { return joints_; }

  // Half-width of the band around a joint over which skin blends between the bones
  // that meet there (hand_skin_weights.h): about the surface radius at the joint.
  double JointBlendBand(int joint) const { return joint_blend_band_[joint]; }

  // The smallest radius of any finger, at the thinnest fingertip: the grid must be
  // finer than this to resolve every finger.
  double ThinnestRadius() const;

  // A box that contains the whole surface.
  Eigen::AlignedBox3d Bounds() const;

 private:
  // The palm: a convex outline in the xy plane, thickened in z and rounded.
  struct PalmSlab {
    std::array<Eigen::Vector2d, 4> outline;  // core outline; the surface is rounding beyond
    double rounding = 0.0;
    // Half-thickness of the core at the wrist, the palm centre and the middle MCP.
    double wrist_half_thickness = 0.0;
    double centre_half_thickness = 0.0;
    double knuckle_half_thickness = 0.0;
    double knuckle_y = 0.0;  // y of the middle MCP
  };
  // The forearm stub: an elliptic cylinder along y with rounded rims, widening away
  // from the wrist.
  struct ForearmStub {
    double start_y = 0.0;
    double end_y = 0.0;
    Eigen::Vector2d wrist_semi_axes = Eigen::Vector2d::Zero();  // x and z, at y <= 0
    Eigen::Vector2d full_semi_axes = Eigen::Vector2d::Zero();   // at y >= full_y
    double full_y = 0.0;
    double rounding = 0.0;
  };

  double PalmDistance(const Eigen::Vector3d& point) const;
  double ForearmDistance(const Eigen::Vector3d& point) const;

  PalmSlab palm_;
  ForearmStub forearm_;
  std::array<RoundCone, 3 * kNumFingers> phalanges_;  // indexed 3 * finger + segment
  std::array<Eigen::Vector3d, kNumJoints> joints_;
  std::array<double, kNumJoints> joint_blend_band_{};  // see JointBlendBand
  double knuckle_blend_ = 0.0;                         // fingers into the palm
  double thenar_blend_ = 0.0;                          // thumb metacarpal into the palm
  double wrist_blend_ = 0.0;                           // forearm into the palm
  double joint_blend_ = 0.0;                           // phalanges of one finger into each other
};

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_SIGNED_DISTANCE_HAND_H_

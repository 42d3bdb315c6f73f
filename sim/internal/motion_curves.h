// Smooth curves behind scenario motion (sim/motion.h): cubic Hermite tracks with
// Catmull-Rom tangents, a C1 rotation spline, smooth envelopes and seeded smooth noise.
// All are pure functions of time.
#ifndef HANDLOOP_SIM_INTERNAL_MOTION_CURVES_H_
#define HANDLOOP_SIM_INTERNAL_MOTION_CURVES_H_

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/random.h"

namespace handloop::sim::internal {

// Quintic smoothstep on [0, 1] (0 outside below, 1 above): C2 joins.
double SmoothStep(double x);

// 0 before start, 1 inside [start + ramp, end - ramp], smoothstep ramps in between.
double Envelope(double t, double start, double end, double ramp);
// Integral of Envelope from start to t: the time a constant rate acts.
double EnvelopeIntegral(double t, double start, double end, double ramp);

// Values at strictly increasing times, interpolated by cubic Hermite segments.
// Tangents: Catmull-Rom at interior keys ((p[i+1] - p[i-1]) / (t[i+1] - t[i-1])),
// zero at the first and last key, so the curve holds still before and after them
// with a continuous velocity (C1 everywhere). Keys are hit exactly.
class CubicTrack {
 public:
  CubicTrack() = default;
  CubicTrack(std::vector<double> times, std::vector<Eigen::VectorXd> values);
  Eigen::VectorXd At(double t) const;

 private:
  std::vector<double> times_;
  std::vector<Eigen::VectorXd> values_;
  std::vector<Eigen::VectorXd> tangents_;
};

// Rotations at strictly increasing times (consecutive ones less than 180 degrees
// apart). Each segment is R_i Exp(h(s)) with h a cubic Hermite in the tangent space of
// R_i, its end tangents set from body angular velocities shared by neighbouring
// segments: C1 in angular velocity. The velocity is zero at the first and last key and
// Catmull-Rom-like in between. For two keys this is slerp timed by a cubic ease.
class RotationTrack {
 public:
  RotationTrack() = default;
  RotationTrack(std::vector<double> times, std::vector<Eigen::Matrix3d> rotations);
  Eigen::Matrix3d At(double t) const;

 private:
  std::vector<double> times_;
  std::vector<Eigen::Matrix3d> rotations_;
  std::vector<Eigen::Vector3d> velocities_;  // body frame, rad/s
};

// Seeded smooth noise of unit standard deviation (within 3%): a uniform cubic B-spline
// (C2) through standard normal knots one `spacing` apart, knot k drawn from
// RandomBits(seed, stream, k, index, sub_index).
double SmoothNoise(std::uint64_t seed, RandomStream stream, std::uint32_t index,
                   std::uint32_t sub_index, double t, double spacing);

Eigen::Vector3d LogRotation(const Eigen::Matrix3d& rotation);
Eigen::Matrix3d ExpRotation(const Eigen::Vector3d& vector);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_MOTION_CURVES_H_

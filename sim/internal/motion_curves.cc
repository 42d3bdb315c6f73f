#include "sim/internal/motion_curves.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace handloop::sim::internal {
namespace {

// Index i of the segment [times[i], times[i + 1]] holding t (times.size() >= 2).
std::size_t Segment(const std::vector<double>& times, double t) {
  const auto next = std::upper_bound(times.begin(), times.end(), t);
  const std::size_t i = static_cast<std::size_t>(next - times.begin());
  return std::clamp<std::size_t>(i, 1, times.size() - 1) - 1;
}

struct HermiteBasis {
  double h00, h10, h01, h11;
};
HermiteBasis Hermite(double s) {
  const double s2 = s * s, s3 = s2 * s;
  return {2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2};
}

Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Inverse of SO(3)'s right Jacobian: maps a body angular velocity at Exp(phi) to the
// rate of phi.
Eigen::Matrix3d InverseRightJacobian(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d hat = Hat(phi);
  const double c = theta < 1e-4 ? 1.0 / 12.0
                                : 1.0 / (theta * theta) -
                                      (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Eigen::Matrix3d::Identity() + 0.5 * hat + c * hat * hat;
}

}  // namespace

double SmoothStep(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

double Envelope(double t, double start, double end, double ramp) {
  if (!(t > start && t < end)) return 0.0;
  if (ramp <= 0.0) return 1.0;
  // The ramps never overlap (ramp <= (end - start) / 2), so their product is each one.
  return SmoothStep((t - start) / ramp) * SmoothStep((end - t) / ramp);
}

double EnvelopeIntegral(double t, double start, double end, double ramp) {
  if (t <= start) return 0.0;
  if (ramp <= 0.0) return std::min(t, end) - start;
  // Integral of SmoothStep over [0, x]; 1/2 over a whole ramp.
  const auto ramp_integral = [](double x) { return x * x * x * x * (2.5 + x * (-3.0 + x)); };
  const double total = end - start - ramp;
  if (t >= end) return total;
  if (t <= start + ramp) return ramp * ramp_integral((t - start) / ramp);
  if (t <= end - ramp) return 0.5 * ramp + (t - start - ramp);
  return total - ramp * ramp_integral((end - t) / ramp);
}

CubicTrack::CubicTrack(std::vector<double> times, std::vector<Eigen::VectorXd> values)
    : times_(std::move(times)), values_(std::move(values)) {
  const std::size_t n = times_.size();
  tangents_.assign(n, Eigen::VectorXd::Zero(values_.front().size()));
  for (std::size_t i = 1; i + 1 < n; ++i) {
    tangents_[i] = (values_[i + 1] - values_[i - 1]) / (times_[i + 1] - times_[i - 1]);
  }
}

Eigen::VectorXd CubicTrack::At(double t) const {
  if (times_.size() == 1 || t <= times_.front()) return values_.front();
  if (t >= times_.back()) return values_.back();
  const std::size_t i = Segment(times_, t);
  const double length = times_[i + 1] - times_[i];
  const HermiteBasis b = Hermite((t - times_[i]) / length);
  return b.h00 * values_[i] + (b.h10 * length) * tangents_[i] + b.h01 * values_[i + 1] +
         (b.h11 * length) * tangents_[i + 1];
}

RotationTrack::RotationTrack(std::vector<double> times, std::vector<Eigen::Matrix3d> rotations)
    : times_(std::move(times)), rotations_(std::move(rotations)) {
  const std::size_t n = times_.size();
  velocities_.assign(n, Eigen::Vector3d::Zero());
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Vector3d before = LogRotation(rotations_[i - 1].transpose() * rotations_[i]);
    const Eigen::Vector3d after = LogRotation(rotations_[i].transpose() * rotations_[i + 1]);
    velocities_[i] = (before + after) / (times_[i + 1] - times_[i - 1]);
  }
}

Eigen::Matrix3d RotationTrack::At(double t) const {
  if (times_.size() == 1 || t <= times_.front()) return rotations_.front();
  if (t >= times_.back()) return rotations_.back();
  const std::size_t i = Segment(times_, t);
  const double length = times_[i + 1] - times_[i];
  const Eigen::Vector3d turn = LogRotation(rotations_[i].transpose() * rotations_[i + 1]);
  const Eigen::Vector3d start_rate = velocities_[i];
  const Eigen::Vector3d end_rate = InverseRightJacobian(turn) * velocities_[i + 1];
  const HermiteBasis b = Hermite((t - times_[i]) / length);
  const Eigen::Vector3d h =
      (b.h10 * length) * start_rate + b.h01 * turn + (b.h11 * length) * end_rate;
  return rotations_[i] * ExpRotation(h);
}

double SmoothNoise(std::uint64_t seed, RandomStream stream, std::uint32_t index,
                   std::uint32_t sub_index, double t, double spacing) {
  const double u = t / spacing;
  // Clamped so absurd times cannot overflow the knot index; real ones are far inside.
  const double k = std::clamp(std::floor(u), -1e9, 1e9);
  const double f = u - k;
  // Offset so knots of negative times get indices of their own.
  const auto knot = [&](int offset) {
    const auto frame =
        static_cast<std::uint32_t>(static_cast<std::int64_t>(k) + offset + (std::int64_t{1} << 31));
    return StandardNormalFromBits(RandomBits(seed, stream, frame, index, sub_index)[0]);
  };
  const double f2 = f * f, f3 = f2 * f, g = 1.0 - f;
  const double value = (g * g * g * knot(-1) + (3 * f3 - 6 * f2 + 4) * knot(0) +
                        (-3 * f3 + 3 * f2 + 3 * f + 1) * knot(1) + f3 * knot(2)) /
                       6.0;
  // The B-spline's variance swings between 0.458 (mid-knot) and 0.5 (at knots);
  // dividing by the root of their mean keeps the deviation within 2.2% of 1.
  return value / std::sqrt(0.479);
}

Eigen::Vector3d LogRotation(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd angle_axis(rotation);
  return angle_axis.angle() * angle_axis.axis();
}

Eigen::Matrix3d ExpRotation(const Eigen::Vector3d& vector) {
  const double angle = vector.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, vector / angle).toRotationMatrix();
}

}  // namespace handloop::sim::internal

#include "tracker/collision_term.h"

#include <cmath>
#include <stdexcept>

#include "tracker/gaussian_overlap.h"

namespace handloop::tracker {
namespace {

bool Adjacent(int a, int b) { return a == b || JointParent(a) == b || JointParent(b) == a; }

// Whether one joint is on the thumb and the other on a finger.
bool ThumbAndFinger(int a, int b) {
  const int fa = JointFinger(a), fb = JointFinger(b);
  return (fa == 0 && fb > 0) || (fb == 0 && fa > 0);
}

}  // namespace

CollisionTerm::CollisionTerm(const HandModel& model, double sigma_scale, double contact,
                             double thumb_contact_scale)
    : sigma_scale_squared_(sigma_scale * sigma_scale) {
  if (!(sigma_scale > 0.0) || !std::isfinite(sigma_scale) || !(contact >= 0.0) ||
      !std::isfinite(contact) || !(thumb_contact_scale > 0.0) ||
      !std::isfinite(thumb_contact_scale)) {
    throw std::invalid_argument(
        "CollisionTerm: sigma_scale must be > 0, contact >= 0 and thumb_contact_scale > 0");
  }
  const std::vector<ModelGaussian>& gaussians = model.gaussians;
  for (size_t p = 0; p < gaussians.size(); ++p) {
    for (size_t q = p + 1; q < gaussians.size(); ++q) {
      if (!Adjacent(gaussians[p].joint, gaussians[q].joint)) {
        pairs_.emplace_back(static_cast<int>(p), static_cast<int>(q));
        // The allowance is a constant of the pair (the sigmas do not change with the
        // pose).
        const double sa = sigma_scale_squared_ * gaussians[p].sigma * gaussians[p].sigma;
        const double sb = sigma_scale_squared_ * gaussians[q].sigma * gaussians[q].sigma;
        const double pair_contact = ThumbAndFinger(gaussians[p].joint, gaussians[q].joint)
                                        ? contact * thumb_contact_scale
                                        : contact;
        const double touch = pair_contact * (gaussians[p].sigma + gaussians[q].sigma);
        allowed_.push_back(pair_contact > 0.0 ? Overlap3d(sa, sb, touch * touch) : 0.0);
      }
    }
  }
  // E(C_h, C_h) at rest: every ordered pair, each Gaussian with itself included.
  const std::vector<PosedGaussian> rest =
      PoseGaussians(model, ForwardKinematics(model.skeleton, Pose::Zero()));
  double sum = 0.0;
  for (size_t p = 0; p < rest.size(); ++p) {
    for (size_t q = 0; q < rest.size(); ++q) {
      sum += Overlap3d(rest[p].sigma * rest[p].sigma, rest[q].sigma * rest[q].sigma,
                       (rest[p].center - rest[q].center).squaredNorm());
    }
  }
  if (sum > 0.0) normalization_ = sum;
}

double CollisionTerm::Evaluate(const EnergyState& state, PoseGradient* gradient,
                               EnergyCounters* counters) const {
  const std::vector<PosedGaussian>& gaussians = *state.gaussians;
  std::vector<Eigen::Vector3d> d_centres;
  if (gradient) d_centres.assign(gaussians.size(), Eigen::Vector3d::Zero());
  double sum = 0.0;
  for (size_t pair = 0; pair < pairs_.size(); ++pair) {
    const auto [p, q] = pairs_[pair];
    const PosedGaussian& a = gaussians[p];
    const PosedGaussian& b = gaussians[q];
    const double sa = sigma_scale_squared_ * a.sigma * a.sigma;
    const double sb = sigma_scale_squared_ * b.sigma * b.sigma;
    const Eigen::Vector3d difference = a.center - b.center;
    const double overlap = Overlap3d(sa, sb, difference.squaredNorm());
    // Without contact the allowance is 0 and every pair with any overlap counts.
    if (overlap <= allowed_[pair]) continue;
    sum += overlap - allowed_[pair];
    if (gradient) {
      const Eigen::Vector3d d_a = -overlap / (sa + sb) * difference;
      d_centres[p] += d_a;
      d_centres[q] -= d_a;
    }
  }
  if (counters) counters->gaussian_pairs += static_cast<std::int64_t>(pairs_.size());
  if (gradient) {
    for (Eigen::Vector3d& d : d_centres) d /= normalization_;
    AddCentreGradients(state, d_centres, gradient);
  }
  return sum / normalization_;
}

}  // namespace handloop::tracker

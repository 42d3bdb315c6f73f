#include "sim/internal/hand_skin_weights.h"

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace handloop::sim::internal {
namespace {

using PrimitiveDistances = std::array<double, SignedDistanceHand::kNumPrimitives>;
// Joint and unnormalized weight; shares below are between 0 and 1.
using Weights = std::vector<std::pair<int, double>>;

// Sorted, normalized influences without the smooth steps' negligible tails.
SkinInfluences ToInfluences(Weights weights) {
  weights.erase(std::remove_if(weights.begin(), weights.end(),
                               [](const auto& weight) { return weight.second < 1e-3; }),
                weights.end());
  std::sort(weights.begin(), weights.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second > b.second : a.first < b.first;
  });
  if (weights.size() > 4) throw std::logic_error("more than four skin influences");
  double total = 0.0;
  for (const auto& weight : weights) total += weight.second;
  SkinInfluences influences;
  float rest = 0.f;
  for (size_t i = 1; i < weights.size(); ++i) {
    influences.joints[i] = weights[i].first;
    influences.weights[i] = static_cast<float>(weights[i].second / total);
    rest += influences.weights[i];
  }
  // The dominant weight absorbs the rounding so the floats sum to 1.
  influences.joints[0] = weights[0].first;
  influences.weights[0] = 1.f - rest;
  return influences;
}

// 0 on the parent's side of a joint, 1 on its own bone's side, smooth over the band.
double PastJoint(const SignedDistanceHand& hand, int joint, const Eigen::Vector3d& point) {
  const auto& joints = hand.joints();
  const Eigen::Vector3d direction = (joints[JointChild(joint)] - joints[joint]).normalized();
  const double band = hand.JointBlendBand(joint);
  return SmoothStep(-band, band, (point - joints[joint]).dot(direction));
}

// How much a point near a finger's first joint follows that finger rather than the
// palm: beyond the joint and on or near the finger's first bone, so the palm centre
// never follows the thumb metacarpal beside it. In the web between two fingers, where
// both are about equally near, the skin stays with the palm, so weights stay
// continuous where the nearest finger changes.
double FingerShare(const SignedDistanceHand& hand, const Eigen::Vector3d& point,
                   const PrimitiveDistances& distances, int finger) {
  const int first = FingerFirstJoint(finger);
  const double band = hand.JointBlendBand(first);
  const double own = distances[SignedDistanceHand::FingerPrimitive(finger, 0)];
  double other = std::numeric_limits<double>::infinity();
  for (int f = 0; f < kNumFingers; ++f) {
    if (f != finger) other = std::min(other, distances[SignedDistanceHand::FingerPrimitive(f, 0)]);
  }
  const double near_bone = 1.0 - SmoothStep(0.0, band, own);
  const double separated = SmoothStep(0.0, 0.5 * band, other - own);
  // The web rule holds only near the knuckle: further out the finger is the finger,
  // however close another one comes.
  const Eigen::Vector3d direction = (hand.joints()[first + 1] - hand.joints()[first]).normalized();
  const double along = (point - hand.joints()[first]).dot(direction);
  const double web = separated + (1.0 - separated) * SmoothStep(0.0, band, along);
  return PastJoint(hand, first, point) * near_bone * web;
}

// Splits share between the palm and the forearm across the wrist.
void AddBody(const SignedDistanceHand& hand, const Eigen::Vector3d& point, double share,
             Weights* weights) {
  const double palm = PastJoint(hand, kWrist, point);
  weights->emplace_back(kWrist, share * palm);
  weights->emplace_back(kForearm, share * (1.0 - palm));
}

}  // namespace

SkinInfluences SkinInfluencesAt(const SignedDistanceHand& hand, const Eigen::Vector3d& point) {
  PrimitiveDistances distances;
  for (int i = 0; i < SignedDistanceHand::kNumPrimitives; ++i) {
    distances[i] = hand.PrimitiveDistance(i, point);
  }
  const int owner =
      static_cast<int>(std::min_element(distances.begin(), distances.end()) - distances.begin());
  const int finger = SignedDistanceHand::PrimitiveFinger(owner);

  Weights weights;
  if (finger < 0) {
    // Palm or forearm: the body, bending at the wrist and following the nearest finger
    // near its knuckle. One finger only, so fingers never pull on each other.
    int nearest = 0;
    for (int f = 1; f < kNumFingers; ++f) {
      if (distances[SignedDistanceHand::FingerPrimitive(f, 0)] <
          distances[SignedDistanceHand::FingerPrimitive(nearest, 0)]) {
        nearest = f;
      }
    }
    const double finger_share = FingerShare(hand, point, distances, nearest);
    AddBody(hand, point, 1.0 - finger_share, &weights);
    weights.emplace_back(FingerFirstJoint(nearest), finger_share);
  } else {
    // A finger bone blends with its parent near its start and its child near its end.
    // The first bone's parent is the body, so it also shares the body's wrist blend.
    const int bone = SignedDistanceHand::PrimitiveBone(owner);
    const int segment = JointChainIndex(bone);
    const double past_start =
        segment == 0 ? FingerShare(hand, point, distances, finger) : PastJoint(hand, bone, point);
    const double past_end = segment < 2 ? PastJoint(hand, bone + 1, point) : 0.0;
    if (segment == 0) {
      AddBody(hand, point, 1.0 - past_start, &weights);
    } else {
      weights.emplace_back(bone - 1, 1.0 - past_start);
    }
    weights.emplace_back(bone, past_start * (1.0 - past_end));
    if (segment < 2) weights.emplace_back(bone + 1, past_start * past_end);
  }
  return ToInfluences(std::move(weights));
}

}  // namespace handloop::sim::internal

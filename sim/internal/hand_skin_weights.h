// Skin weights of the procedural hand of signed_distance_hand.h, from the distances to
// its primitives.
//
// A surface point belongs to the bone whose primitive is nearest. That bone blends with
// its parent near its start and with its child near its end, over about the surface
// radius at the joint, and never with another finger. Palm and forearm points follow
// the nearest finger near its knuckle, except in the web between two fingers.
#ifndef HANDLOOP_SIM_INTERNAL_HAND_SKIN_WEIGHTS_H_
#define HANDLOOP_SIM_INTERNAL_HAND_SKIN_WEIGHTS_H_

#include <Eigen/Core>

#include "sim/hand_mesh.h"
#include "sim/internal/signed_distance_hand.h"

namespace handloop::sim::internal {

// At most four influences, sorted and summing to 1 (see SkinInfluences). Smooth in the
// point, so neighbouring vertices get similar weights.
SkinInfluences SkinInfluencesAt(const SignedDistanceHand& hand, const Eigen::Vector3d& point);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_HAND_SKIN_WEIGHTS_H_

// The hand model: a mixture of 3D isotropic Gaussians attached to the bones of the
// kinematic skeleton (paper section 3.2), each with its part label (DESIGN.md's 12
// labels: 1 palm, 2 wrist/forearm, 3..12 thumb, index, middle, ring, pinky, proximal
// then distal).
#ifndef HANDLOOP_TRACKER_HAND_MODEL_H_
#define HANDLOOP_TRACKER_HAND_MODEL_H_

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "tracker/kinematics.h"

namespace handloop::tracker {

struct ModelGaussian {
  int joint = 0;                                     // the frame it is attached to
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // in that joint's frame at rest, mm
  double sigma = 10.0;                               // mm; its 1-sigma sphere is the surface
  std::uint8_t label = 0;                            // part label
};

struct HandModel {
  Skeleton skeleton;
  std::vector<ModelGaussian> gaussians;
};

// The default model of an average adult right (or mirrored left) hand: hand length
// (wrist to middle fingertip) 185 mm, palm width 85 mm, like the simulator's default
// mesh; the 1-sigma spheres of its Gaussians approximate the hand's surface.
HandModel DefaultHandModel(Side side = Side::kRight);

// The default model scaled for a user (paper section 6): lengths along the fingers
// by length_scale, across the palm by width_scale, every sigma by sigma_scale.
HandModel ScaledHandModel(const HandModel& model, double length_scale, double width_scale,
                          double sigma_scale);

// A posed model Gaussian: centre in the camera frame.
struct PosedGaussian {
  Eigen::Vector3d center;
  double sigma;
  int joint;
  std::uint8_t label;
};

// Centres of the model's Gaussians for a posed skeleton, in model order.
std::vector<PosedGaussian> PoseGaussians(const HandModel& model, const PosedSkeleton& posed);

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_HAND_MODEL_H_

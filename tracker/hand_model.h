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
  int joint = 0;  // the frame it is attached to
  // From the joint's rest position, in the joint's frame (hand-frame axes at rest), mm.
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  double sigma = 10.0;     // mm; its 1-sigma sphere is the surface
  std::uint8_t label = 0;  // part label
};

struct HandModel {
  Skeleton skeleton;
  std::vector<ModelGaussian> gaussians;
};

// The default model of an average adult right (or mirrored left) hand: hand length
// (wrist to middle fingertip) 185 mm, palm width 85 mm, the skeleton of the
// simulator's default mesh; the 1-sigma spheres of its 38 Gaussians approximate the
// hand's surface (palm, every phalanx, the thumb and a forearm stub). The left model
// is the exact mirror of the right in x.
HandModel DefaultHandModel(Side side = Side::kRight);

// A model scaled for a user (paper section 6): the palm (forearm root, wrist, thumb
// CMC and finger MCP joints, and the Gaussians on the forearm and wrist frames)
// stretches along the fingers (hand-frame y) by length_scale and across (x) and
// through (z) the palm by width_scale; finger and thumb bones keep their directions
// and grow by length_scale, with their Gaussians; every sigma is multiplied by
// sigma_scale. Joint axes are derived anew (MakeSkeleton). Keeps the model's side.
// Throws std::invalid_argument unless all three scales are positive.
HandModel ScaledHandModel(const HandModel& model, double length_scale, double width_scale,
                          double sigma_scale);

// The three scales of a per-user model (paper section 6).
struct HandScales {
  double length = 1.0;
  double width = 1.0;
  double sigma = 1.0;
};

// A posed model Gaussian: centre in the camera frame.
struct PosedGaussian {
  Eigen::Vector3d center;
  double sigma;
  int joint;
  std::uint8_t label;
};

// Centres of the model's Gaussians for a posed skeleton, in model order. Every
// Gaussian's joint must lie in [0, kNumJoints) (unchecked: this runs in the optimizer's
// inner loop).
std::vector<PosedGaussian> PoseGaussians(const HandModel& model, const PosedSkeleton& posed);
// The same into *posed_gaussians (resized to the model's count), so an optimizer's
// inner loop reuses one buffer.
void PoseGaussians(const HandModel& model, const PosedSkeleton& posed,
                   std::vector<PosedGaussian>* posed_gaussians);

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_HAND_MODEL_H_

// Poses and images shared by the energy terms' tests: header-only, as the test build
// lists test sources by glob.
#ifndef HANDLOOP_TESTS_TRACKER_ENERGY_TEST_SCENES_H_
#define HANDLOOP_TESTS_TRACKER_ENERGY_TEST_SCENES_H_

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "tracker/camera.h"
#include "tracker/depth_gaussians.h"
#include "tracker/energy_term.h"
#include "tracker/hand_model.h"
#include "tracker/pose.h"

namespace handloop::tracker::testing {

// The hand at 400 mm, palm to the camera: the frame the energy tests work around.
inline Pose BasePose() {
  Pose pose = Pose::Zero();
  pose[kGlobalTy] = 50.0;
  pose[kGlobalTz] = 400.0;
  return pose;
}

// A pose within the joint limits near BasePose: global offsets of a few cm and tens of
// degrees, joint angles anywhere in their ranges. std::mt19937_64 is specified by
// the standard, and the conversion to [0, 1) is ours, so poses are the same everywhere.
inline Pose RandomPose(std::mt19937_64& random) {
  const auto uniform = [&random] { return (random() >> 11) * (1.0 / 9007199254740992.0); };
  Pose pose = BasePose();
  for (int dof = 0; dof < 3; ++dof) pose[dof] += (uniform() - 0.5) * 60.0;
  for (int dof = 3; dof < 6; ++dof) pose[dof] += (uniform() - 0.5) * 0.8;
  for (int dof = 6; dof < kNumDofs; ++dof) {
    const DofInfo& info = GetDofInfo(dof);
    pose[dof] = info.lower + uniform() * (info.upper - info.lower);
  }
  return pose;
}

// The model's own projected mixture at pose: one image Gaussian per model Gaussian
// (mu_p, sigma_p, d_p), as paper section 3.2 defines the projection.
inline std::vector<ImageGaussian> ProjectedModel(const HandModel& model, const Pose& pose,
                                                 const CameraIntrinsics& intrinsics) {
  const double focal = std::sqrt(intrinsics.fx * intrinsics.fy);
  std::vector<ImageGaussian> image;
  for (const PosedGaussian& g : PoseGaussians(model, ForwardKinematics(model.skeleton, pose))) {
    ImageGaussian q;
    q.center = {intrinsics.fx * g.center.x() / g.center.z() + intrinsics.cx,
                intrinsics.fy * g.center.y() / g.center.z() + intrinsics.cy};
    q.sigma = g.sigma * focal / g.center.z();
    q.depth = g.center.z() - g.sigma;
    q.size = 1;
    q.valid_pixels = 1;
    image.push_back(q);
  }
  return image;
}

// One term at pose, through an EnergyState as Energy builds it; counters, when not
// null, get its work.
inline double EvaluateTerm(const EnergyTerm& term, const HandModel& model, const Pose& pose,
                           PoseGradient* gradient, EnergyCounters* counters = nullptr) {
  const PosedSkeleton posed = ForwardKinematics(model.skeleton, pose);
  const std::vector<PosedGaussian> gaussians = PoseGaussians(model, posed);
  EnergyState state;
  state.pose = &pose;
  state.model = &model;
  state.posed = &posed;
  state.gaussians = &gaussians;
  return term.Evaluate(state, gradient, counters);
}

}  // namespace handloop::tracker::testing

#endif  // HANDLOOP_TESTS_TRACKER_ENERGY_TEST_SCENES_H_

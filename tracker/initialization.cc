#include "tracker/initialization.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace handloop::tracker {
namespace {

constexpr int kWristKeypoint = 0;
constexpr int kMiddleKnuckleKeypoint = 9;

bool IsAbduction(int dof) {
  return dof == kIndexMcpAbd || dof == kMiddleMcpAbd || dof == kRingMcpAbd || dof == kPinkyMcpAbd;
}

Pose WithRotation(const Eigen::Matrix3d& rotation) {
  Pose pose = Pose::Zero();
  const Eigen::Vector3d euler = EulerXyzFromRotation(rotation);
  pose[kGlobalRx] = euler.x();
  pose[kGlobalRy] = euler.y();
  pose[kGlobalRz] = euler.z();
  return pose;
}

}  // namespace

Eigen::Vector3d EulerXyzFromRotation(const Eigen::Matrix3d& r) {
  // R = Rz(c) Ry(b) Rx(a): R(2,0) = -sin b, R(2,1) = cos b sin a, R(1,0) = sin c cos b.
  const double b = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double a = std::atan2(r(2, 1), r(2, 2));
  const double c = std::atan2(r(1, 0), r(0, 0));
  return {a, b, c};
}

std::vector<Pose> InitialPoses(const HandModel& model, const HandBlob& blob) {
  const PosedSkeleton rest = ForwardKinematics(model.skeleton, Pose::Zero());
  const auto keypoints = rest.Keypoints();
  const Eigen::Vector3d long_axis =
      (keypoints[kMiddleKnuckleKeypoint] - keypoints[kWristKeypoint]).normalized();
  const double rest_angle = std::atan2(long_axis.y(), long_axis.x());
  double mean_sigma = 0.0;
  for (const auto& g : model.gaussians) mean_sigma += g.sigma;
  mean_sigma /= static_cast<double>(model.gaussians.size());
  const Eigen::Vector3d target = blob.centroid + Eigen::Vector3d(0, 0, mean_sigma);

  std::vector<Pose> poses;
  for (const double curl : {0.0, 0.6}) {
    for (const double flip : {0.0, M_PI}) {
      for (const double offset : {0.0, -M_PI / 6, M_PI / 6}) {
        for (const double facing : {0.0, M_PI}) {
          // Palm away: a half turn about the hand's own long axis; then a turn about
          // the camera's axis puts the long axis onto the blob's.
          const double roll = blob.image_angle + flip + offset - rest_angle;
          const Eigen::Matrix3d rotation =
              Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
              Eigen::AngleAxisd(facing, long_axis).toRotationMatrix();
          Pose pose = WithRotation(rotation);
          for (int dof = kIndexMcpFlex; dof < kNumDofs; ++dof) {
            if (!IsAbduction(dof)) pose[dof] = curl;
          }
          Eigen::Vector3d mean = Eigen::Vector3d::Zero();
          const std::vector<PosedGaussian> posed =
              PoseGaussians(model, ForwardKinematics(model.skeleton, pose));
          for (const PosedGaussian& g : posed) mean += g.center;
          mean /= static_cast<double>(posed.size());
          const Eigen::Vector3d translation = target - mean;
          for (int axis = 0; axis < 3; ++axis) pose[kGlobalTx + axis] = translation[axis];
          poses.push_back(pose);
        }
      }
    }
  }
  return poses;
}

InitializationResult InitializeFromBlob(Energy& energy, Energy* guided, const HandBlob& blob,
                                        const InitializationConfig& config,
                                        const OptimizerConfig& optimizer) {
  energy.smoothness().ClearHistory();
  if (guided != nullptr) guided->smoothness().ClearHistory();
  OptimizerConfig trial = optimizer;
  trial.iterations = config.iterations;
  InitializationResult result;
  bool first = true;
  const auto consider = [&](const Pose& pose, double depth_energy, bool from_guided) {
    if (first || depth_energy > result.energy) {
      result.pose = pose;
      result.energy = depth_energy;
      result.guided = from_guided;
      first = false;
    }
  };
  for (const Pose& start : InitialPoses(energy.model(), blob)) {
    const OptimizerResult optimized = MaximizeEnergy(energy, start, trial);
    ++result.trials;
    result.iterations += optimized.iterations;
    consider(optimized.pose, optimized.energy, false);
    if (guided == nullptr) continue;
    const OptimizerResult labelled = MaximizeEnergy(*guided, start, trial);
    ++result.trials;
    result.iterations += labelled.iterations;
    consider(labelled.pose, energy.Evaluate(labelled.pose, nullptr), true);
  }
  OptimizerConfig final_stage = optimizer;
  final_stage.iterations = config.final_iterations;
  const OptimizerResult refined = MaximizeEnergy(energy, result.pose, final_stage);
  result.iterations += refined.iterations;
  result.pose = refined.pose;
  result.energy = refined.energy;
  return result;
}

}  // namespace handloop::tracker

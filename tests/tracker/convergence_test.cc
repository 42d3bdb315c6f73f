// The tracker's optimizer on depth the simulator renders: the default hand mesh
// through the senz3d sensor model, started from a pose 10-20 degrees off per finger
// DOF and 20 mm off in position, must reach a mean fingertip error within 8 mm in at
// most 30 iterations. The tracker side sees only the depth image and intrinsics.
#include <gtest/gtest.h>

#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "sim/hand_rig.h"
#include "sim/mesh_generator.h"
#include "sim/simulated_camera.h"
#include "tests/sim/test_hands.h"
#include "tracker/depth_gaussians.h"
#include "tracker/energy.h"
#include "tracker/optimizer.h"

namespace handloop::tracker {
namespace {

using sim::testing::DefaultRig;

double MeanFingertipError(const std::array<Eigen::Vector3d, kNumKeypoints>& estimate,
                          const std::array<Eigen::Vector3d, sim::kNumKeypoints>& truth) {
  double sum = 0.0;
  for (int tip : {4, 8, 12, 16, 20}) sum += (estimate[tip] - truth[tip]).norm();
  return sum / 5.0;
}

// Tracks each named pose from an offset start; returns the poses whose mean fingertip
// error ends within 8 mm. Prints the errors and the energies at the result and at
// the truth.
std::vector<std::string> ConvergedPoses(const std::vector<std::string>& poses,
                                        const EnergySettings& settings) {
  const sim::CameraIntrinsics sim_intrinsics;
  CameraIntrinsics intrinsics;  // the same Senz3D defaults, the tracker's own type
  sim::SimulatedCamera camera(DefaultRig(), sim_intrinsics,
                              sim::LoadSensorProfile("senz3d").parameters, /*seed=*/21);
  const HandModel model = DefaultHandModel();
  OptimizerConfig config;
  config.iterations = 30;
  std::mt19937_64 random(99);
  const auto sign = [&random] { return (random() & 1) ? 1.0 : -1.0; };
  const auto uniform = [&random] { return (random() >> 11) * (1.0 / 9007199254740992.0); };
  std::vector<std::string> converged;
  for (const std::string& name : poses) {
    sim::SceneState scene;
    scene.hand_pose = *sim::FindNamedPose(name);
    scene.hand_pose.dofs[1] = 50.0;
    scene.hand_pose.dofs[2] = 400.0;
    sim::CapturedFrame frame;
    camera.Capture(scene, 0, 0.0, &frame);

    Energy energy(model, intrinsics, std::make_shared<DepthSimilarityFactor>(), settings.weights,
                  12.0, settings.options);
    energy.SetImage(ComputeDepthGaussians(frame.sensor.depth, DepthGaussiansConfig()).gaussians);
    // The same DOF conventions on both sides: the truth in tracker DOFs is the sim's.
    Pose truth;
    for (int dof = 0; dof < kNumDofs; ++dof) truth[dof] = scene.hand_pose.dofs[dof];
    Pose start = truth;
    for (int dof = 0; dof < 3; ++dof) start[dof] += sign() * 20.0 / std::sqrt(3.0);
    for (int dof = kThumbCmcFlex; dof < kNumDofs; ++dof) {
      start[dof] += sign() * (10.0 + 10.0 * uniform()) * M_PI / 180.0;
    }
    const OptimizerResult result = MaximizeEnergy(energy, start, config);
    EXPECT_LE(result.iterations, 30);
    const auto& true_keypoints = frame.truth.keypoints_camera;
    const double before =
        MeanFingertipError(ForwardKinematics(model.skeleton, start).Keypoints(), true_keypoints);
    const double after = MeanFingertipError(
        ForwardKinematics(model.skeleton, result.pose).Keypoints(), true_keypoints);
    std::cout << name << ": mean fingertip error " << before << " -> " << after << " mm in "
              << result.iterations << " iterations; energy " << result.energy << " (truth "
              << energy.Evaluate(truth, nullptr) << ")\n";
    if (after < 8.0) converged.push_back(name);
  }
  return converged;
}

TEST(ConvergenceTest, ReachesOpenPosesFromAnOffsetStart) {
  const std::vector<std::string> poses = {"open", "relaxed", "count_3", "tiger_grasp"};
  EXPECT_EQ(ConvergedPoses(poses, PaperEnergy()), poses);
}

// The anatomical energy (tracker/README.md, "Convergence"): soft exclusivity in E_sim,
// collisions beyond contact weighted 5, the DIP-PIP coupling and the MCP abduction
// limit in flexion.
TEST(ConvergenceTest, AnatomicalEnergyReachesElevenPosesIncludingPinchFromAnOffsetStart) {
  const std::vector<std::string> poses = {"open",    "relaxed", "count_3", "tiger_grasp",
                                          "count_2", "count_4", "count_5", "pinch",
                                          "point",   "v_sign",  "count_1"};
  EXPECT_EQ(ConvergedPoses(poses, AnatomicalEnergy()), poses);
}

// The fist (with count_1 again): 7.6 mm from this start, 11 of 24 seeded starts
// (convergence_sweep_test.cc). Narrow: with collision weight 3-4.5 the fist ends 8.4 mm
// from here (the ring and pinky MCP valleys are flat at the truth, tracker/README.md),
// and before the simulator's fist and count_1 stopped sinking the thumb 6.4 mm into the
// middle finger it was 11.2 mm.
TEST(ConvergenceTest, AnatomicalEnergyReachesTheFistFromAnOffsetStart) {
  const std::vector<std::string> poses = {"fist", "count_1"};
  EXPECT_EQ(ConvergedPoses(poses, AnatomicalEnergy()), poses);
}

// Not yet: on these the depth-only energy is higher at the pose the optimizer finds
// than at the truth (a curled finger slid over data another part explains), so no
// optimizer settings help. Issue 4 stays open on it; the forest's label term (issue 6)
// is the paper's answer for part of it.
TEST(ConvergenceTest, DISABLED_ReachesCurledPosesFromAnOffsetStart) {
  const std::vector<std::string> poses = {"fist", "pinch", "point", "v_sign"};
  EXPECT_EQ(ConvergedPoses(poses, PaperEnergy()), poses);
}

}  // namespace
}  // namespace handloop::tracker

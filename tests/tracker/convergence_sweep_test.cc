// Experiment harness (disabled): every named pose from several offset starts, with the
// energy's options from the environment (tracker/README.md, "Convergence"). Run with
//   tracker_test --gtest_also_run_disabled_tests --gtest_filter='*Sweep*'
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "sim/hand_rig.h"
#include "sim/mesh_generator.h"
#include "sim/simulated_camera.h"
#include "tests/sim/test_helpers.h"
#include "tracker/depth_gaussians.h"
#include "tracker/energy.h"
#include "tracker/gaussian_overlap.h"
#include "tracker/optimizer.h"

namespace handloop::tracker {
namespace {

using sim::testing::EnvironmentNumber;

TEST(ConvergenceSweep, DISABLED_AllPoses) {
  const sim::HandRig rig =
      sim::BuildRig(sim::GenerateHandMesh(sim::HandShape(), sim::Side::kRight), sim::Side::kRight);
  const sim::CameraIntrinsics sim_intrinsics;
  CameraIntrinsics intrinsics;
  sim::SimulatedCamera camera(rig, sim_intrinsics, sim::LoadSensorProfile("senz3d").parameters,
                              /*seed=*/21);
  const HandModel model = DefaultHandModel();
  // ANATOMICAL=1 starts from AnatomicalEnergy() instead of the paper's.
  const EnergySettings base =
      EnvironmentNumber("ANATOMICAL", 0) > 0 ? AnatomicalEnergy() : PaperEnergy();
  EnergyWeights weights = base.weights;
  weights.collision = EnvironmentNumber("COL_W", weights.collision);
  weights.coupling = EnvironmentNumber("CPL_W", weights.coupling);
  weights.abduction_flexion = EnvironmentNumber("ABF_W", weights.abduction_flexion);
  EnergyOptions options = base.options;
  options.coupling_ratio = EnvironmentNumber("CPL_RATIO", options.coupling_ratio);
  options.abduction_reduction = EnvironmentNumber("ABF_C", options.abduction_reduction);
  options.collision_contact = EnvironmentNumber("COL_CONTACT", options.collision_contact);
  options.collision_thumb_contact_scale =
      EnvironmentNumber("THUMB_C", options.collision_thumb_contact_scale);
  options.surface_depth_scale = EnvironmentNumber("DEPTH_K", options.surface_depth_scale);
  options.collision_sigma_scale = EnvironmentNumber("COL_SCALE", options.collision_sigma_scale);
  options.exclusivity.cap_scale = EnvironmentNumber("EXCL_CAP", options.exclusivity.cap_scale);
  options.exclusivity.sharpness = EnvironmentNumber("EXCL_N", options.exclusivity.sharpness);
  const double collision_scale = options.collision_sigma_scale;
  const int seeds = static_cast<int>(EnvironmentNumber("SEEDS", 4));
  OptimizerConfig config;
  config.iterations = 30;
  config.joint_step = EnvironmentNumber("JOINT_STEP", config.joint_step);
  config.global_rotation_step = EnvironmentNumber("ROT_STEP", config.global_rotation_step);
  config.translation_step_mm = EnvironmentNumber("TRANS_STEP", config.translation_step_mm);
  config.grow = EnvironmentNumber("GROW", config.grow);
  config.shrink = EnvironmentNumber("SHRINK", config.shrink);
  const std::vector<std::string> poses = {"open",    "relaxed", "count_5", "tiger_grasp",
                                          "count_1", "count_2", "count_3", "count_4",
                                          "fist",    "pinch",   "point",   "v_sign"};
  int converged = 0, runs = 0, test_passed = 0;
  double total_error = 0.0;
  const char* only = std::getenv("POSES");  // optional comma-separated subset
  for (size_t pose_index = 0; pose_index < poses.size(); ++pose_index) {
    const std::string& name = poses[pose_index];
    if (only && ("," + std::string(only) + ",").find("," + name + ",") == std::string::npos) {
      continue;
    }
    sim::SceneState scene;
    scene.hand_pose = *sim::FindNamedPose(name);
    scene.hand_pose.dofs[1] = 50.0;
    scene.hand_pose.dofs[2] = 400.0;
    sim::CapturedFrame frame;
    camera.Capture(scene, 0, 0.0, &frame);
    Energy energy(model, intrinsics, std::make_shared<DepthSimilarityFactor>(), weights, 12.0,
                  options);
    energy.SetImage(ComputeDepthGaussians(frame.sensor.depth, DepthGaussiansConfig()).gaussians);
    Pose truth;
    for (int dof = 0; dof < kNumDofs; ++dof) truth[dof] = scene.hand_pose.dofs[dof];
    const auto& true_keypoints = frame.truth.keypoints_camera;
    const auto error = [&](const Pose& pose) {
      const auto keypoints = ForwardKinematics(model.skeleton, pose).Keypoints();
      double sum = 0.0;
      for (int tip : {4, 8, 12, 16, 20}) sum += (keypoints[tip] - true_keypoints[tip]).norm();
      return sum / 5.0;
    };
    const double truth_energy = energy.Evaluate(truth, nullptr);
    const OptimizerResult from_truth = MaximizeEnergy(energy, truth, config);
    std::printf("%-12s truth E %.4f | from truth: E %.4f err %5.2f |", name.c_str(), truth_energy,
                from_truth.energy, error(from_truth.pose));
    if (EnvironmentNumber("DEBUG", 0) > 0) {
      EnergyParts t, f;
      energy.Evaluate(truth, nullptr, &t);
      energy.Evaluate(from_truth.pose, nullptr, &f);
      std::printf(
          "\n  parts truth sim %.4f col %.4f lim %.4f cpl %.4f | found sim %.4f col %.4f lim %.4f "
          "cpl %.4f\n ",
          t.similarity, t.collision, t.limits, t.coupling, f.similarity, f.collision, f.limits,
          f.coupling);
      for (int dof = 0; dof < kNumDofs; ++dof) {
        const double d = from_truth.pose[dof] - truth[dof];
        std::printf(" %.*s %.1f", static_cast<int>(GetDofInfo(dof).name.size()),
                    GetDofInfo(dof).name.data(), dof < 3 ? d : d * 180.0 / M_PI);
      }
      std::printf("\n");
      // Which term pulls each drifting DOF: the change of each part when only that DOF
      // moves from the truth to the pose found.
      for (int dof = 0; dof < kNumDofs; ++dof) {
        const double d = from_truth.pose[dof] - truth[dof];
        if (std::abs(dof < 3 ? d : d * 180.0 / M_PI) < 3.0) continue;
        Pose moved = truth;
        moved[dof] = from_truth.pose[dof];
        EnergyParts m;
        energy.Evaluate(moved, nullptr, &m);
        std::printf("   %-16.*s dE %+.4f: sim %+.4f col %+.4f lim %+.4f cpl %+.4f\n",
                    static_cast<int>(GetDofInfo(dof).name.size()), GetDofInfo(dof).name.data(),
                    m.total - t.total, m.similarity - t.similarity, m.collision - t.collision,
                    m.limits - t.limits, m.coupling - t.coupling);
      }
    }
    if (EnvironmentNumber("DEBUG", 0) > 1) {
      // The collision pairs at the truth and at the pose found, largest first.
      CollisionTerm collision(model, collision_scale, options.collision_contact,
                              options.collision_thumb_contact_scale);
      for (const Pose* pose : std::vector<const Pose*>{&truth, &from_truth.pose}) {
        const auto posed = PoseGaussians(model, ForwardKinematics(model.skeleton, *pose));
        std::vector<std::pair<double, std::pair<int, int>>> list;
        for (const auto& [p, q] : collision.pairs()) {
          const double sa = collision_scale * collision_scale * posed[p].sigma * posed[p].sigma;
          const double sb = collision_scale * collision_scale * posed[q].sigma * posed[q].sigma;
          const double o = Overlap3d(sa, sb, (posed[p].center - posed[q].center).squaredNorm());
          list.push_back({o / collision.normalization(), {p, q}});
        }
        std::sort(list.rbegin(), list.rend());
        std::printf("  col %s:", pose == &truth ? "truth" : "found");
        for (int i = 0; i < 8; ++i) {
          const auto [p, q] = list[i].second;
          std::printf(" %d(j%d l%d)-%d(j%d l%d) %.4f", p, posed[p].joint, posed[p].label, q,
                      posed[q].joint, posed[q].label, list[i].first);
        }
        std::printf("\n");
      }
    }
    if (EnvironmentNumber("SCAN", 0) > 0) {
      // E along single finger DOFs through the truth.
      for (int dof : {kRingMcpFlex, kRingPipFlex, kPinkyMcpFlex, kPinkyPipFlex, kMiddleMcpFlex,
                      kIndexMcpFlex}) {
        std::printf("  scan %-16.*s", static_cast<int>(GetDofInfo(dof).name.size()),
                    GetDofInfo(dof).name.data());
        for (int deg = -30; deg <= 30; deg += 5) {
          Pose moved = truth;
          moved[dof] += deg * M_PI / 180.0;
          EnergyParts e;
          energy.Evaluate(moved, nullptr, &e);
          std::printf(" %+d:%.4f", deg, e.total);
        }
        std::printf("\n");
      }
    }
    if (EnvironmentNumber("DEBUG", 0) > 2) {
      // Pairs pressed into each other at the truth: centre distance against the sum of
      // the radii.
      CollisionTerm collision(model, collision_scale, options.collision_contact,
                              options.collision_thumb_contact_scale);
      const auto posed = PoseGaussians(model, ForwardKinematics(model.skeleton, truth));
      for (const auto& [p, q] : collision.pairs()) {
        const double d = (posed[p].center - posed[q].center).norm();
        const double r = posed[p].sigma + posed[q].sigma;
        if (d < r) {
          std::printf("  pressed %d(j%d s%.1f)-%d(j%d s%.1f): d %.1f r %.1f depth %.1f\n", p,
                      posed[p].joint, posed[p].sigma, q, posed[q].joint, posed[q].sigma, d, r,
                      r - d);
        }
      }
    }
    {
      // The start convergence_test.cc uses for this pose: one random(99) stream per
      // list of poses there, consumed in the list's order.
      const std::vector<std::string> ten = {"open",    "relaxed", "count_3", "tiger_grasp",
                                            "count_2", "count_4", "count_5", "pinch",
                                            "point",   "v_sign"};
      const std::vector<std::string> curled = {"fist", "count_1"};
      size_t skip = std::find(ten.begin(), ten.end(), name) - ten.begin();
      if (skip == ten.size()) skip = std::find(curled.begin(), curled.end(), name) - curled.begin();
      std::mt19937_64 random(99);
      const auto sign = [&random] { return (random() & 1) ? 1.0 : -1.0; };
      const auto uniform = [&random] { return (random() >> 11) * (1.0 / 9007199254740992.0); };
      Pose start;
      for (size_t k = 0; k <= skip; ++k) {
        start = truth;
        for (int dof = 0; dof < 3; ++dof) start[dof] += sign() * 20.0 / std::sqrt(3.0);
        for (int dof = kThumbCmcFlex; dof < kNumDofs; ++dof) {
          start[dof] += sign() * (10.0 + 10.0 * uniform()) * M_PI / 180.0;
        }
      }
      const OptimizerResult test_result = MaximizeEnergy(energy, start, config);
      const double after = error(test_result.pose);
      std::printf(" test %5.2f->%5.2f (E %.4f) |", error(start), after, test_result.energy);
      if (EnvironmentNumber("DEBUG", 0) > 0) {
        std::printf("\n  test start: ");
        for (int dof = 0; dof < kNumDofs; ++dof) {
          const double d = start[dof] - truth[dof];
          std::printf(" %.*s %.1f", static_cast<int>(GetDofInfo(dof).name.size()),
                      GetDofInfo(dof).name.data(), dof < 3 ? d : d * 180.0 / M_PI);
        }
        std::printf("\n  test result:");
        for (int dof = 0; dof < kNumDofs; ++dof) {
          const double d = test_result.pose[dof] - truth[dof];
          std::printf(" %.*s %.1f", static_cast<int>(GetDofInfo(dof).name.size()),
                      GetDofInfo(dof).name.data(), dof < 3 ? d : d * 180.0 / M_PI);
        }
        const auto keypoints = ForwardKinematics(model.skeleton, test_result.pose).Keypoints();
        // The energy with one finger's DOFs (or the global ones) put back to the truth.
        std::printf("\n  E with truth for:");
        const char* names[] = {"global", "thumb", "index", "middle", "ring", "pinky"};
        for (int part = 0; part < 6; ++part) {
          Pose moved = test_result.pose;
          const int first = part == 0 ? 0 : kThumbCmcFlex + 4 * (part - 1);
          const int count = part == 0 ? 6 : 4;
          for (int dof = first; dof < first + count; ++dof) moved[dof] = truth[dof];
          EnergyParts a, b;
          energy.Evaluate(test_result.pose, nullptr, &a);
          energy.Evaluate(moved, nullptr, &b);
          std::printf(" %s %+.4f (sim %+.4f col %+.4f cpl %+.4f abf %+.4f)", names[part],
                      b.total - a.total, b.similarity - a.similarity, b.collision - a.collision,
                      b.coupling - a.coupling, b.abduction_flexion - a.abduction_flexion);
        }
        if (EnvironmentNumber("PERG", 0) > 0) {
          // E_sim of each model Gaussian alone (no exclusivity), truth against result.
          std::printf("\n  per Gaussian (result - truth):");
          for (size_t g = 0; g < model.gaussians.size(); ++g) {
            HandModel one = model;
            one.gaussians = {model.gaussians[g]};
            Energy single(one, intrinsics, std::make_shared<DepthSimilarityFactor>(),
                          EnergyWeights(), 12.0, EnergyOptions());
            single.SetImage(
                ComputeDepthGaussians(frame.sensor.depth, DepthGaussiansConfig()).gaussians);
            EnergyParts a, b;
            single.Evaluate(truth, nullptr, &a);
            single.Evaluate(test_result.pose, nullptr, &b);
            if (std::abs(b.similarity - a.similarity) > 0.0005) {
              std::printf(" g%zu(j%d) %+.4f", g, model.gaussians[g].joint,
                          b.similarity - a.similarity);
            }
          }
        }
        std::printf("\n  tip errors:");
        for (int tip : {4, 8, 12, 16, 20}) {
          std::printf(" %.1f", (keypoints[tip] - true_keypoints[tip]).norm());
        }
        std::printf("\n");
      }
      test_passed += after < 8.0;
    }
    for (int seed = 0; seed < seeds; ++seed) {
      std::mt19937_64 random(99 + 1000 * seed + 17 * pose_index);
      const auto sign = [&random] { return (random() & 1) ? 1.0 : -1.0; };
      const auto uniform = [&random] { return (random() >> 11) * (1.0 / 9007199254740992.0); };
      Pose start = truth;
      for (int dof = 0; dof < 3; ++dof) start[dof] += sign() * 20.0 / std::sqrt(3.0);
      for (int dof = kThumbCmcFlex; dof < kNumDofs; ++dof) {
        start[dof] += sign() * (10.0 + 10.0 * uniform()) * M_PI / 180.0;
      }
      const OptimizerResult result = MaximizeEnergy(energy, start, config);
      const double after = error(result.pose);
      std::printf(" s%d %5.2f->%5.2f (E %.4f)", seed, error(start), after, result.energy);
      converged += after < 8.0;
      total_error += after;
      ++runs;
    }
    std::printf("\n");
  }
  std::printf("converged %d of %d, mean error %.2f mm; test starts %d of 12\n", converged, runs,
              total_error / runs, test_passed);
}

// The cost of one evaluation (value and gradient) on the fist's depth, paper energy
// against the anatomical one (BM_EnergyGradient/anatomical measures the open hand).
TEST(ConvergenceSweep, DISABLED_EvaluationCost) {
  const sim::HandRig rig =
      sim::BuildRig(sim::GenerateHandMesh(sim::HandShape(), sim::Side::kRight), sim::Side::kRight);
  sim::SimulatedCamera camera(rig, sim::CameraIntrinsics(),
                              sim::LoadSensorProfile("senz3d").parameters, /*seed=*/21);
  sim::SceneState scene;
  scene.hand_pose = *sim::FindNamedPose("fist");
  scene.hand_pose.dofs[1] = 50.0;
  scene.hand_pose.dofs[2] = 400.0;
  sim::CapturedFrame frame;
  camera.Capture(scene, 0, 0.0, &frame);
  const auto image = ComputeDepthGaussians(frame.sensor.depth, DepthGaussiansConfig()).gaussians;
  Pose pose;
  for (int dof = 0; dof < kNumDofs; ++dof) pose[dof] = scene.hand_pose.dofs[dof];
  for (int improved = 0; improved < 2; ++improved) {
    const EnergySettings settings = improved ? AnatomicalEnergy() : PaperEnergy();
    Energy energy(DefaultHandModel(), CameraIntrinsics(), std::make_shared<DepthSimilarityFactor>(),
                  settings.weights, 12.0, settings.options);
    energy.SetImage(image);
    for (int with_gradient = 0; with_gradient < 2; ++with_gradient) {
      PoseGradient gradient;
      const int n = 2000;
      double sink = 0.0;
      const auto begin = std::chrono::steady_clock::now();
      for (int i = 0; i < n; ++i) {
        pose[kIndexMcpFlex] += 1e-6;
        sink += energy.Evaluate(pose, with_gradient ? &gradient : nullptr);
      }
      const double us =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - begin)
              .count() /
          n;
      std::printf("%s energy, %s: %.1f us per evaluation (%zu image Gaussians; %g)\n",
                  improved ? "anatomical" : "paper", with_gradient ? "value+gradient" : "value", us,
                  image.size(), sink);
    }
  }
}

}  // namespace
}  // namespace handloop::tracker

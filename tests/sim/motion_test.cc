#include "sim/motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "sim/scenario.h"
#include "tests/sim/test_helpers.h"

namespace handloop::sim {
namespace {

using testing::kDeg;
const std::string kExamples = std::string(HANDLOOP_SOURCE_DIR) + "/scenarios/examples/";

ScenarioScene SceneOf(const std::string& duration_and_motion) {
  return ScenarioScene(ParseScenario("name: t\n" + duration_and_motion, "test.yaml"));
}

// 20 joint angles, 3 position coordinates, then the rotation's log relative to R0.
Eigen::VectorXd Coordinates(const HandPose& pose) {
  Eigen::VectorXd x(kNumDofs - 3);
  for (int d = 0; d < 3; ++d) x[d] = pose.dofs[d];
  for (int d = kNumGlobalDofs; d < kNumDofs; ++d) x[d - 3] = pose.dofs[d];
  return x;
}

double RotationAngle(const Eigen::Matrix3d& rotation) {
  return Eigen::AngleAxisd(rotation).angle();
}

// Largest change of the finite-difference velocity between neighbouring steps,
// relative to the largest velocity: near dt / T for a C1 curve, near 1 at a kink.
double VelocityJump(const ScenarioScene& scene, double t0, double t1, double dt) {
  double max_speed = 0.0, max_jump = 0.0;
  Eigen::VectorXd previous_velocity;
  Eigen::Vector3d previous_rate = Eigen::Vector3d::Zero();
  Eigen::VectorXd x = Coordinates(scene.HandPoseAt(t0));
  Eigen::Matrix3d r = scene.HandPoseAt(t0).GlobalTransform().linear();
  for (double t = t0 + dt; t <= t1; t += dt) {
    const HandPose pose = scene.HandPoseAt(t);
    const Eigen::VectorXd next = Coordinates(pose);
    const Eigen::Matrix3d next_r = pose.GlobalTransform().linear();
    const Eigen::AngleAxisd turn(next_r * r.transpose());
    const Eigen::VectorXd velocity = (next - x) / dt;
    const Eigen::Vector3d rate = turn.angle() * turn.axis() / dt;
    if (previous_velocity.size()) {
      max_jump = std::max(max_jump, (velocity - previous_velocity).lpNorm<Eigen::Infinity>());
      max_jump = std::max(max_jump, (rate - previous_rate).lpNorm<Eigen::Infinity>());
    }
    max_speed = std::max({max_speed, velocity.lpNorm<Eigen::Infinity>(), rate.norm()});
    previous_velocity = velocity;
    previous_rate = rate;
    x = next;
    r = next_r;
  }
  return max_speed > 0.0 ? max_jump / max_speed : 0.0;
}

const std::string kKeyframes =
    "duration_s: 3\nmotion:\n  keyframes:\n"
    "    - {t: 0, pose: open, position_mm: [0, 0, 400]}\n"
    "    - {t: 0.7, pose: fist, position_mm: [50, 20, 350], rotation_deg: [0, 40, 0]}\n"
    "    - {t: 1.5, pose: pinch, position_mm: [-30, 0, 420], rotation_deg: [20, 40, 30]}\n"
    "    - {t: 2.5, pose: point, position_mm: [0, 0, 400], rotation_deg: [0, 0, 0]}\n";

TEST(MotionTest, KeyframesAreHitExactly) {
  const Scenario scenario = ParseScenario("name: t\n" + kKeyframes, "test.yaml");
  const ScenarioScene scene(scenario);
  for (const Keyframe& keyframe : scenario.motion.keyframes) {
    const HandPose pose = scene.HandPoseAt(keyframe.time_s);
    for (int d = 0; d < kNumDofs; ++d) {
      if (d >= 3 && d < kNumGlobalDofs) continue;  // Euler angles: compare matrices
      EXPECT_NEAR(pose.dofs[d], keyframe.pose.dofs[d], 1e-9) << GetDofInfo(d).name;
    }
    EXPECT_LT(RotationAngle(pose.GlobalTransform().linear().transpose() *
                            keyframe.pose.GlobalTransform().linear()),
              1e-9);
  }
  // Holds still before the first and after the last keyframe.
  EXPECT_EQ(Coordinates(scene.HandPoseAt(2.9)), Coordinates(scene.HandPoseAt(2.5)));
}

TEST(MotionTest, InterpolationIsContinuousAndC1) {
  const ScenarioScene scene = SceneOf(kKeyframes);
  // A kink (velocity jump) would give a relative jump near 1; C1 gives about dt / T.
  EXPECT_LT(VelocityJump(scene, 0.0, 3.0, 1e-3), 0.02);
  // Positions change by little per millisecond: no jump anywhere.
  for (double t = 0.0; t < 3.0; t += 1e-3) {
    const Eigen::VectorXd step =
        Coordinates(scene.HandPoseAt(t + 1e-3)) - Coordinates(scene.HandPoseAt(t));
    ASSERT_LT(step.lpNorm<Eigen::Infinity>(), 0.5) << t;
  }
}

TEST(MotionTest, SlerpHalfwayOfAQuarterTurnIsAnEighth) {
  const ScenarioScene scene = SceneOf(
      "duration_s: 1\nmotion:\n  keyframes:\n    - {t: 0}\n    - {t: 1, rotation_deg: [0, 90, "
      "0]}\n");
  const Eigen::Matrix3d start = scene.HandPoseAt(0.0).GlobalTransform().linear();
  const Eigen::Matrix3d half = scene.HandPoseAt(0.5).GlobalTransform().linear();
  const Eigen::Matrix3d end = scene.HandPoseAt(1.0).GlobalTransform().linear();
  EXPECT_NEAR(RotationAngle(start.transpose() * half), 45 * kDeg, 1e-9);
  EXPECT_NEAR(RotationAngle(half.transpose() * end), 45 * kDeg, 1e-9);
  // On the great circle: about the same axis throughout.
  const Eigen::AngleAxisd quarter(start.transpose() *
                                  scene.HandPoseAt(0.25).GlobalTransform().linear());
  EXPECT_NEAR(std::abs(quarter.axis().y()), 1.0, 1e-9);
}

TEST(MotionTest, OscillateHasItsAmplitudeAndFrequency) {
  const ScenarioScene scene = SceneOf(
      "duration_s: 3\nmotion:\n  keyframes:\n    - {t: 0, dofs: {index_mcp_flex: 40}}\n"
      "  oscillate:\n    - {dofs: [index_mcp_flex], amplitude_deg: 20, frequency_hz: 2.5, "
      "phase_deg: 30, start_s: 0.5, end_s: 2.5, ramp_s: 0}\n");
  const int dof = *FindDof("index_mcp_flex");
  double low = 1e9, high = -1e9;
  int crossings = 0;
  double previous = 20 * kDeg * std::sin(30 * kDeg);
  for (double t = 0.501; t < 2.5; t += 1e-3) {
    const double value = scene.HandPoseAt(t).dofs[dof] - 40 * kDeg;
    EXPECT_NEAR(value, 20 * kDeg * std::sin(2 * M_PI * 2.5 * (t - 0.5) + 30 * kDeg), 1e-12);
    low = std::min(low, value);
    high = std::max(high, value);
    if ((value > 0) != (previous > 0)) ++crossings;
    previous = value;
  }
  EXPECT_NEAR(high, 20 * kDeg, 1e-4);
  EXPECT_NEAR(low, -20 * kDeg, 1e-4);
  EXPECT_EQ(crossings, 10);  // 2.5 Hz over 2 s: 5 periods, 2 crossings each
  EXPECT_EQ(scene.HandPoseAt(0.3).dofs[dof], 40 * kDeg);  // outside its window
}

const std::string kWalk =
    "duration_s: 10\nmotion:\n  keyframes:\n    - {t: 0, pose: relaxed}\n"
    "  random_walk:\n    - {dofs: [fingers], sigma_deg: 40, correlation_s: 0.3, seed: ";

TEST(MotionTest, RandomWalkStaysInLimitsAndFollowsItsSeed) {
  const ScenarioScene a = SceneOf(kWalk + "5}\n");
  const ScenarioScene same = SceneOf(kWalk + "5}\n");
  const ScenarioScene other = SceneOf(kWalk + "6}\n");
  double max_difference = 0.0, max_move = 0.0;
  const HandPose relaxed = *FindNamedPose("relaxed");
  for (int frame = 0; frame < a.frame_count(); ++frame) {
    const double t = a.FrameTime(frame);
    const HandPose pose = a.HandPoseAt(t);
    for (int d = kNumGlobalDofs; d < kNumDofs; ++d) {
      ASSERT_GT(pose.dofs[d], GetDofInfo(d).lower) << GetDofInfo(d).name << " at " << t;
      ASSERT_LT(pose.dofs[d], GetDofInfo(d).upper) << GetDofInfo(d).name << " at " << t;
      max_move = std::max(max_move, std::abs(pose.dofs[d] - relaxed.dofs[d]));
      max_difference =
          std::max(max_difference, std::abs(pose.dofs[d] - other.HandPoseAt(t).dofs[d]));
    }
    ASSERT_EQ(0, std::memcmp(pose.dofs.data(), same.HandPoseAt(t).dofs.data(), sizeof(pose.dofs)));
  }
  EXPECT_GT(max_move, 30 * kDeg);        // it does wander
  EXPECT_GT(max_difference, 20 * kDeg);  // and another seed wanders elsewhere
  // Sharper than keyframes (knots 0.3 s apart, the tanh knee), still far from a kink's 1.
  EXPECT_LT(VelocityJump(a, 0.0, 10.0, 1e-3), 0.1);
}

TEST(MotionTest, RotateGivesItsAngularVelocity) {
  const ScenarioScene scene = SceneOf(
      "duration_s: 2\nmotion:\n  keyframes:\n    - {t: 0, rotation_deg: [20, 0, 0]}\n"
      "  rotate:\n    - {axis: [0, 0, 2], deg_per_s: 400, start_s: 0.2, end_s: 1.8, ramp_s: "
      "0.1}\n");
  for (int frame = 20; frame < 100; ++frame) {
    const Eigen::Matrix3d r0 = scene.HandPoseAt(scene.FrameTime(frame)).GlobalTransform().linear();
    const Eigen::Matrix3d r1 =
        scene.HandPoseAt(scene.FrameTime(frame + 1)).GlobalTransform().linear();
    const Eigen::AngleAxisd step(r1 * r0.transpose());  // world-frame increment
    EXPECT_NEAR(step.angle() * 60.0, 400 * kDeg, 1e-9) << frame;
    EXPECT_NEAR(step.axis().z(), 1.0, 1e-9);
  }
  // The ramp makes the spin start and stop smoothly.
  EXPECT_LT(VelocityJump(scene, 0.0, 2.0, 1e-3), 0.02);
}

TEST(MotionTest, LeaveViewTakesTheWristOutOfTheImageAndBack) {
  const Scenario scenario = ParseScenario(
      "name: t\nduration_s: 3\ncamera: {path: {type: static, position_mm: [0, 0, -100], "
      "rotation_deg: [0, 10, 0]}}\n"
      "motion:\n  keyframes:\n    - {t: 0, position_mm: [70, 0, 300]}\n"
      "  leave_view:\n    - {start_s: 1, duration_s: 1, direction: right, distance_mm: 500}\n",
      "test.yaml");
  const ScenarioScene scene(scenario);
  const CameraIntrinsics& k = scenario.camera.intrinsics;
  const auto wrist_pixel = [&](double t) {
    const SceneState state = scene.At(t);
    return k.Project(state.camera_from_world * state.hand_pose.GlobalTransform().translation());
  };
  const auto inside = [&](const Eigen::Vector2d& p) {
    return p.x() >= 0 && p.x() < k.width && p.y() >= 0 && p.y() < k.height;
  };
  EXPECT_TRUE(inside(wrist_pixel(0.9)));
  EXPECT_FALSE(inside(wrist_pixel(1.5)));
  EXPECT_GT(wrist_pixel(1.5).x(), k.width);  // right in the image
  EXPECT_TRUE(inside(wrist_pixel(2.1)));
  EXPECT_EQ(Coordinates(scene.HandPoseAt(2.1)), Coordinates(scene.HandPoseAt(0.9)));
  EXPECT_LT(VelocityJump(scene, 0.0, 3.0, 1e-3), 0.03);
}

TEST(MotionTest, CameraPathsAndOccluders) {
  const Scenario scenario = LoadScenario(kExamples + "complete.yaml");
  const ScenarioScene scene(scenario);
  EXPECT_EQ(scene.frame_count(), 120);
  EXPECT_EQ(scene.FrameTimes().back(), 119.0 / 30.0);
  // The worn camera bobs: its vertical position spans about twice the amplitude.
  double low = 1e9, high = -1e9;
  for (double t = 0.0; t < 4.0; t += 0.01) {
    const double y = scene.WorldFromCameraAt(t).translation().y();
    low = std::min(low, y);
    high = std::max(high, y);
  }
  EXPECT_GT(high - low, 25.0);
  EXPECT_LT(high - low, 40.0);
  const std::vector<Primitive> primitives = scene.PrimitivesAt(1.75);
  ASSERT_EQ(primitives.size(), 5u);
  EXPECT_EQ(primitives[0].type, Primitive::Type::kPlane);
  EXPECT_EQ(primitives[0].object_id, kObjectBackground);
  EXPECT_EQ(primitives[2].type, Primitive::Type::kSphere);
  EXPECT_NEAR(primitives[2].center.x(), 0.0, 1e-9);  // halfway along its eased path
  EXPECT_EQ(primitives[3].object_id, kObjectOccluder + 1);
  EXPECT_NEAR((primitives[4].end - primitives[4].center).norm(), 120.0, 1e-9);
  EXPECT_EQ(scene.PrimitivesAt(0.0)[2].center, Eigen::Vector3d(-250, 0, 300));
}

TEST(MotionTest, SameTimeSameStateBitwise) {
  const Scenario scenario = LoadScenario(kExamples + "complete.yaml");
  const ScenarioScene a(scenario);
  const ScenarioScene b(LoadScenario(kExamples + "complete.yaml"));
  for (double t : {0.0, 0.37, 1.234, 2.9, 3.5, 3.99}) {
    const SceneState first = a.At(t);
    b.At(t + 0.5);  // another query in between changes nothing
    const SceneState second = b.At(t);
    EXPECT_EQ(0, std::memcmp(first.hand_pose.dofs.data(), second.hand_pose.dofs.data(),
                             sizeof(first.hand_pose.dofs)));
    EXPECT_EQ(0, std::memcmp(first.camera_from_world.data(), second.camera_from_world.data(),
                             sizeof(double) * 16));
    ASSERT_EQ(first.primitives.size(), second.primitives.size());
    for (std::size_t i = 0; i < first.primitives.size(); ++i) {
      EXPECT_EQ(first.primitives[i].center, second.primitives[i].center);
      EXPECT_EQ(first.primitives[i].end, second.primitives[i].end);
    }
  }
}

}  // namespace
}  // namespace handloop::sim

// The scene of a scenario as a pure, deterministic function of time: the hand's
// ground-truth pose, the camera's pose and the scene primitives (sim/scenario.h).
//
// The hand's motion is composed in this order (scenarios/README.md):
//  1. keyframes: joint angles and position by cubic Hermite segments with Catmull-Rom
//     tangents (zero velocity at the first and last keyframe, so C1 throughout, holding
//     still before the first and after the last), rotation by a C1 spline on SO(3)
//     (slerp eased in and out for two keyframes);
//  2. oscillations are added, joint angles clamped to their limits;
//  3. random walks are added, a joint angle's walk compressed smoothly (tanh) into the
//     room its limits leave so it stays smooth and inside them;
//  4. rotation-DOF offsets (oscillate/random_walk on global_r*) turn the hand about
//     world axes through the wrist, then `rotate` spins it about its axis;
//  5. leave_view displaces the wrist along a camera direction and back;
//  6. joint angles are clamped to their limits.
// Same time, same state, bitwise: nothing depends on call order or threads.
#ifndef HANDLOOP_SIM_MOTION_H_
#define HANDLOOP_SIM_MOTION_H_

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "sim/hand_frame_renderer.h"
#include "sim/scenario.h"

namespace handloop::sim {

class ScenarioScene {
 public:
  // Copies what it needs from the scenario.
  explicit ScenarioScene(const Scenario& scenario);

  // Everything at a time (seconds); times outside [0, duration] are allowed (the
  // keyframes hold, generators act inside their windows only).
  SceneState At(double time_s) const;
  HandPose HandPoseAt(double time_s) const;  // world frame
  Eigen::Isometry3d WorldFromCameraAt(double time_s) const;
  Eigen::Isometry3d CameraFromWorldAt(double time_s) const {
    return WorldFromCameraAt(time_s).inverse();
  }
  std::vector<Primitive> PrimitivesAt(double time_s) const;  // world frame

  int frame_count() const;
  double FrameTime(int frame) const;
  std::vector<double> FrameTimes() const;

 private:
  struct Impl;  // immutable, so copies share it
  std::shared_ptr<const Impl> impl_;
};

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_MOTION_H_

#include "sim/motion.h"

#include <algorithm>
#include <cmath>

#include "sim/internal/motion_curves.h"

namespace handloop::sim {
namespace {

using internal::Envelope;
using internal::SmoothNoise;
using internal::SmoothStep;

constexpr int kNumJointDofs = kNumDofs - kNumGlobalDofs;

// A joint angle's walk w added to q, compressed into the room the limits leave: the
// identity for the first half of the room, then a tanh knee (C2 at the join) that never
// reaches the limit. Smooth in w and q, so the walk stays C1 inside the limits.
double SquashIntoLimits(double w, double q, double lower, double upper) {
  const double room = w > 0.0 ? upper - q : q - lower;
  if (room <= 0.0) return 0.0;
  const double knee = 0.5 * room;
  const double size = std::abs(w);
  if (size <= knee) return w;
  return std::copysign(knee + (room - knee) * std::tanh((size - knee) / (room - knee)), w);
}

void ClampJoints(HandPose* pose) {
  for (int dof = kNumGlobalDofs; dof < kNumDofs; ++dof) {
    const DofInfo& info = GetDofInfo(dof);
    pose->dofs[dof] = std::clamp(pose->dofs[dof], info.lower, info.upper);
  }
}

}  // namespace

struct ScenarioScene::Impl {
  double fps;
  int frame_count;
  ScenarioCamera camera;
  std::vector<BackgroundPlane> planes;
  std::vector<Occluder> occluders;
  std::vector<internal::CubicTrack> occluder_tracks;  // for smooth paths
  ScenarioMotion motion;
  internal::CubicTrack joint_track;  // the 20 joint angles, then the 3 position coordinates
  internal::RotationTrack rotation_track;

  Eigen::Vector3d OccluderCentre(std::size_t i, double t) const {
    const Occluder& occluder = occluders[i];
    if (occluder.linear && occluder.times_s.size() == 2) {
      const double s = std::clamp(
          (t - occluder.times_s[0]) / (occluder.times_s[1] - occluder.times_s[0]), 0.0, 1.0);
      return (1.0 - s) * occluder.positions_mm[0] + s * occluder.positions_mm[1];
    }
    return occluder_tracks[i].At(t);
  }
};

ScenarioScene::ScenarioScene(const Scenario& scenario) {
  auto impl = std::make_shared<Impl>();
  impl->fps = scenario.fps;
  impl->frame_count = scenario.FrameCount();
  impl->camera = scenario.camera;
  impl->planes = scenario.planes;
  impl->occluders = scenario.occluders;
  for (const Occluder& occluder : scenario.occluders) {
    std::vector<Eigen::VectorXd> positions(occluder.positions_mm.begin(),
                                           occluder.positions_mm.end());
    impl->occluder_tracks.emplace_back(occluder.times_s, positions);
  }
  impl->motion = scenario.motion;
  std::vector<double> times;
  std::vector<Eigen::VectorXd> values;
  std::vector<Eigen::Matrix3d> rotations;
  for (const Keyframe& keyframe : scenario.motion.keyframes) {
    times.push_back(keyframe.time_s);
    Eigen::VectorXd value(kNumJointDofs + 3);
    for (int j = 0; j < kNumJointDofs; ++j) value[j] = keyframe.pose.dofs[kNumGlobalDofs + j];
    for (int i = 0; i < 3; ++i) value[kNumJointDofs + i] = keyframe.pose.dofs[i];
    values.push_back(value);
    rotations.push_back(keyframe.pose.GlobalTransform().linear());
  }
  impl->joint_track = internal::CubicTrack(times, values);
  impl->rotation_track = internal::RotationTrack(times, rotations);
  impl_ = impl;
}

int ScenarioScene::frame_count() const { return impl_->frame_count; }
double ScenarioScene::FrameTime(int frame) const { return frame / impl_->fps; }

std::vector<double> ScenarioScene::FrameTimes() const {
  std::vector<double> times(impl_->frame_count);
  for (int i = 0; i < impl_->frame_count; ++i) times[i] = FrameTime(i);
  return times;
}

HandPose ScenarioScene::HandPoseAt(double t) const {
  const ScenarioMotion& motion = impl_->motion;
  const Eigen::VectorXd base = impl_->joint_track.At(t);
  HandPose pose;
  for (int j = 0; j < kNumJointDofs; ++j) pose.dofs[kNumGlobalDofs + j] = base[j];
  Eigen::Vector3d position = base.tail<3>();
  Eigen::Vector3d rotation_offset = Eigen::Vector3d::Zero();  // Euler, world axes

  // Adds a generator's value: mm to translation DOFs, radians to the rest.
  const auto add = [&](int dof, double mm, double rad, bool squash) {
    if (dof < 3) {
      position[dof] += mm;
    } else if (dof < kNumGlobalDofs) {
      rotation_offset[dof - 3] += rad;
    } else if (squash) {
      const DofInfo& info = GetDofInfo(dof);
      pose.dofs[dof] += SquashIntoLimits(rad, pose.dofs[dof], info.lower, info.upper);
    } else {
      pose.dofs[dof] += rad;
    }
  };
  for (const Oscillation& osc : motion.oscillations) {
    const double envelope = Envelope(t, osc.start_s, osc.end_s, osc.ramp_s);
    if (envelope == 0.0) continue;
    const double wave =
        envelope * std::sin(2.0 * M_PI * osc.frequency_hz * (t - osc.start_s) + osc.phase_rad);
    for (int dof : osc.dofs) add(dof, osc.amplitude_mm * wave, osc.amplitude_rad * wave, false);
  }
  ClampJoints(&pose);
  for (std::size_t g = 0; g < motion.random_walks.size(); ++g) {
    const RandomWalk& walk = motion.random_walks[g];
    const double envelope = Envelope(t, walk.start_s, walk.end_s, walk.ramp_s);
    if (envelope == 0.0) continue;
    for (int dof : walk.dofs) {
      const double noise =
          envelope * SmoothNoise(walk.seed, RandomStream::kMotionRandomWalk,
                                 static_cast<std::uint32_t>(dof), static_cast<std::uint32_t>(g),
                                 t - walk.start_s, walk.correlation_s);
      add(dof, walk.sigma_mm * noise, walk.sigma_rad * noise, true);
    }
  }

  Eigen::Matrix3d rotation =
      EulerXyzToMatrix(rotation_offset.x(), rotation_offset.y(), rotation_offset.z()) *
      impl_->rotation_track.At(t);
  for (const Rotation& spin : motion.rotations) {
    const double angle =
        spin.rad_per_s * internal::EnvelopeIntegral(t, spin.start_s, spin.end_s, spin.ramp_s);
    rotation = Eigen::AngleAxisd(angle, spin.axis).toRotationMatrix() * rotation;
  }
  for (const LeaveView& leave : motion.leave_views) {
    const double end = leave.start_s + leave.duration_s;
    if (!(t > leave.start_s && t < end)) continue;
    const double away = leave.transition_s <= 0.0
                            ? 1.0
                            : SmoothStep((t - leave.start_s) / leave.transition_s) *
                                  SmoothStep((end - t) / leave.transition_s);
    // The direction is fixed when leaving, so a moving camera does not bend the path.
    const Eigen::Vector3d direction = WorldFromCameraAt(leave.start_s).linear() * leave.direction;
    position += away * leave.distance_mm * direction;
  }
  ClampJoints(&pose);
  Eigen::Isometry3d global = Eigen::Isometry3d::Identity();
  global.linear() = rotation;
  global.translation() = position;
  pose.SetGlobalTransform(global);
  return pose;
}

Eigen::Isometry3d ScenarioScene::WorldFromCameraAt(double t) const {
  const ScenarioCamera& camera = impl_->camera;
  const Eigen::Vector3d& angles = camera.placement.rotation_rad;
  const Eigen::Matrix3d base = EulerXyzToMatrix(angles.x(), angles.y(), angles.z());
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  world_from_camera.linear() = base;
  world_from_camera.translation() = camera.placement.position_mm;
  if (!camera.egocentric) return world_from_camera;
  const EgocentricPath& ego = *camera.egocentric;
  // A step lifts and drops the head once; the body sways to one side every other step.
  const double step = 2.0 * M_PI * ego.step_frequency_hz * t;
  const Eigen::Vector3d offset(ego.sway_amplitude_mm * std::sin(0.5 * step),
                               ego.bob_amplitude_mm * std::sin(step), 0.0);
  const double pitch = ego.nod_amplitude_rad * std::cos(step);
  const double yaw = ego.yaw_drift_rad * SmoothNoise(ego.seed, RandomStream::kCameraPath, 0, 0, t,
                                                     ego.yaw_drift_correlation_s);
  world_from_camera.translation() += base * offset;
  // Yaw about the camera's vertical (y, down), nod about its x axis.
  world_from_camera.linear() = base * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX());
  return world_from_camera;
}

std::vector<Primitive> ScenarioScene::PrimitivesAt(double t) const {
  std::vector<Primitive> primitives;
  for (const BackgroundPlane& plane : impl_->planes) {
    Primitive primitive;
    primitive.type = Primitive::Type::kPlane;
    primitive.center = plane.point_mm;
    primitive.normal = plane.normal;
    primitive.object_id = kObjectBackground;
    primitives.push_back(primitive);
  }
  for (std::size_t i = 0; i < impl_->occluders.size(); ++i) {
    const Occluder& occluder = impl_->occluders[i];
    Primitive primitive;
    primitive.type = occluder.type;
    primitive.object_id = static_cast<std::uint8_t>(kObjectOccluder + i);
    primitive.radius = occluder.radius_mm;
    const Eigen::Vector3d centre = impl_->OccluderCentre(i, t);
    const Eigen::Vector3d& angles = occluder.rotation_rad;
    const Eigen::Matrix3d rotation = EulerXyzToMatrix(angles.x(), angles.y(), angles.z());
    primitive.center = centre;
    if (occluder.type == Primitive::Type::kBox) {
      primitive.half_extents = 0.5 * occluder.size_mm;
      primitive.rotation = rotation;
    } else if (occluder.type == Primitive::Type::kCapsule) {
      const Eigen::Vector3d half = 0.5 * occluder.length_mm * rotation.col(0);
      primitive.center = centre - half;
      primitive.end = centre + half;
    }
    primitives.push_back(primitive);
  }
  return primitives;
}

SceneState ScenarioScene::At(double time_s) const {
  SceneState state;
  state.hand_pose = HandPoseAt(time_s);
  state.camera_from_world = CameraFromWorldAt(time_s);
  state.primitives = PrimitivesAt(time_s);
  return state;
}

}  // namespace handloop::sim

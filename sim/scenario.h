// Scenario files: one YAML file says everything a closed-loop run needs (the hand,
// the camera and its path, the sensor, scene extras, the motion, tracker overrides and
// the pass/fail criteria). scenarios/README.md documents every key.
//
// Parsing is all or nothing: any problem (unknown key at any level, wrong type, value
// out of range, unknown pose, DOF, sensor profile or key, missing file, keyframe times
// that do not increase) throws InputError "file:line: key.path: problem" and returns
// nothing. Angles are given in degrees in the file and stored in radians here;
// lengths in millimetres, times in seconds.
#ifndef HANDLOOP_SIM_SCENARIO_H_
#define HANDLOOP_SIM_SCENARIO_H_

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim/camera.h"
#include "sim/faults.h"
#include "sim/hand_pose.h"
#include "sim/hand_skeleton.h"
#include "sim/mesh_generator.h"
#include "sim/render.h"
#include "sim/sensor_parameters.h"

namespace handloop::sim {

// Where a value came from, for messages of later stages (the harness's criteria).
struct SourceLocation {
  std::string file;
  int line = 0;  // 1-based
  std::string Text() const { return file + ":" + std::to_string(line); }
};

struct ScenarioHand {
  std::filesystem::path mesh_file;  // empty = the default generated mesh
  Side side = Side::kRight;
  HandShape shape;                      // for the generated mesh
  std::vector<std::string> shape_keys;  // KEY=VALUE as written, in file order
};

// A camera pose in the world: world_from_camera = T(position) * R(rotation), R by the
// Euler convention of hand_pose.h.
struct CameraPlacement {
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_rad = Eigen::Vector3d::Zero();
};

// Head-like motion of a worn camera about its placement, in the camera's own axes:
// vertical bob at the step frequency, lateral sway at half of it, a nod (pitch) at the
// step frequency and a slow seeded yaw drift. The world moves with the body.
struct EgocentricPath {
  double step_frequency_hz = 1.8;
  double bob_amplitude_mm = 15.0;
  double sway_amplitude_mm = 10.0;
  double nod_amplitude_rad = 0.0175;     // 1 degree
  double yaw_drift_rad = 0.087;          // 5 degrees: sigma of the drift
  double yaw_drift_correlation_s = 2.0;  // knot spacing of the drift
  std::uint64_t seed = 1;                // default: the scenario's seed
};

struct ScenarioCamera {
  std::string intrinsics_name = "senz3d";  // "senz3d" or "custom"
  CameraIntrinsics intrinsics;
  CameraPlacement placement;
  std::optional<EgocentricPath> egocentric;  // unset = static
};

struct ScenarioSensor {
  SensorProfile profile;  // loaded, with the overrides of `set` applied and recorded
};

struct BackgroundPlane {
  Eigen::Vector3d point_mm = {0.0, 0.0, 600.0};
  Eigen::Vector3d normal = {0.0, 0.0, -1.0};  // unit
};

// A moving occluder: a sphere, box or capsule whose centre follows a path.
struct Occluder {
  Primitive::Type type = Primitive::Type::kSphere;
  double radius_mm = 30.0;                                 // sphere, capsule
  Eigen::Vector3d size_mm = {60.0, 60.0, 60.0};            // box: full extents
  double length_mm = 100.0;                                // capsule: segment along local x
  Eigen::Vector3d rotation_rad = Eigen::Vector3d::Zero();  // box and capsule axes
  // Path: keyframes of the centre; two of them for `from`/`to` over [start_s, end_s].
  std::vector<double> times_s;
  std::vector<Eigen::Vector3d> positions_mm;
  bool linear = true;  // from/to: constant speed; keyframes: Catmull-Rom
};

// One keyframe: a complete hand pose at a time. Unset parts carry over from the
// previous keyframe (the first starts from `open` at (0, 0, 400) facing the camera).
struct Keyframe {
  double time_s = 0.0;
  HandPose pose;  // joint angles, position and rotation (world frame)
  SourceLocation where;
};

// Generators act on DOF indices; amplitudes in the DOF's unit (rad or mm).
struct Oscillation {
  std::vector<int> dofs;
  double amplitude_rad = 0.0;  // joint angles and global rotation DOFs
  double amplitude_mm = 0.0;   // translation DOFs
  double frequency_hz = 1.0;
  double phase_rad = 0.0;
  double start_s = 0.0;
  double end_s = 1e300;  // default: the scenario's end
  double ramp_s = 0.2;   // smooth fade in and out of the amplitude
};

struct RandomWalk {
  std::vector<int> dofs;
  double sigma_rad = 0.0;
  double sigma_mm = 0.0;
  double correlation_s = 0.5;
  std::uint64_t seed = 1;  // default: the scenario's seed
  double start_s = 0.0;
  double end_s = 1e300;
  double ramp_s = 0.2;
};

struct Rotation {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();  // world frame, unit; about the wrist
  double rad_per_s = 0.0;
  double start_s = 0.0;
  double end_s = 1e300;
  double ramp_s = 0.2;  // angular velocity ramps up and down smoothly
};

struct LeaveView {
  double start_s = 0.0;
  double duration_s = 1.0;                               // from leaving until back on the base path
  double transition_s = 0.3;                             // each of going out and coming back
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // camera frame at start_s, unit
  double distance_mm = 400.0;
};

struct ScenarioMotion {
  std::vector<Keyframe> keyframes;  // at least one, times strictly increasing
  std::vector<Oscillation> oscillations;
  std::vector<RandomWalk> random_walks;
  std::vector<Rotation> rotations;
  std::vector<LeaveView> leave_views;
};

struct Criterion {
  std::string metric;  // [a-z0-9_.]+; the harness checks it names a metric
  std::optional<double> min;
  std::optional<double> max;
  // true: reported, never failing the scenario; false: gates. Unset: the harness
  // decides (wall-clock metrics optional, every other metric gating).
  std::optional<bool> optional;
  SourceLocation where;
};

struct Scenario {
  SourceLocation source;  // the file (line 0)
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  double fps = 60.0;
  double duration_s = 0.0;
  ScenarioHand hand;
  ScenarioCamera camera;
  ScenarioSensor sensor;
  std::vector<BackgroundPlane> planes;
  std::vector<Occluder> occluders;
  ScenarioMotion motion;
  std::map<std::string, std::string> tracker;  // opaque KEY=VALUE, checked by the tracker
  std::map<std::string, SourceLocation> tracker_lines;
  std::vector<Criterion> criteria;
  std::vector<Fault> faults;  // in file order (sim/faults.h)
  bool expect_pass = true;

  // Frames at t_i = i / fps for every t_i < duration_s.
  int FrameCount() const;
  double FrameTime(int frame) const { return frame / fps; }
};

// Reads and validates a scenario file; relative paths inside it (mesh, sensor profile
// file) are relative to the file's folder. Throws InputError.
Scenario LoadScenario(const std::filesystem::path& path);

// The same from text; source_name is used in messages and relative paths are resolved
// against its folder.
Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_SCENARIO_H_

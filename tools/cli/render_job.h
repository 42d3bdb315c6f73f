// Rendering a list of frames to disk: shared by `handloop render` and `handloop demo`.
#ifndef HANDLOOP_TOOLS_CLI_RENDER_JOB_H_
#define HANDLOOP_TOOLS_CLI_RENDER_JOB_H_

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/camera.h"
#include "sim/faults.h"
#include "sim/hand_frame_renderer.h"
#include "sim/hand_rig.h"
#include "sim/sensor_parameters.h"
#include "sim/simulated_camera.h"
#include "tools/cli/staged_directory.h"

namespace handloop::cli {

// Where the hand comes from: a mesh file and how to read it.
struct RigOptions {
  std::string mesh_path;
  std::string side;       // "", "left" or "right"
  std::string units;      // "", "m", "cm" or "mm"
  std::string joint_map;  // YAML mapping file
};
void AddRigOptions(CLI::App* app, RigOptions* options, bool mesh_required);
sim::HandRig LoadRig(const RigOptions& options);

// Camera intrinsics and pose.
struct CameraOptions {
  sim::CameraIntrinsics intrinsics;
  std::string position_mm = "0,0,0";   // camera centre in the world
  std::string rotation_deg = "0,0,0";  // world from camera, Euler x-y-z as the hand's
};
void AddCameraOptions(CLI::App* app, CameraOptions* options);
Eigen::Isometry3d CameraFromWorld(const CameraOptions& options);

// The sensor model: a profile, overrides and the seed of its noise.
struct SensorOptions {
  std::string profile = "senz3d";
  std::vector<std::string> settings;  // KEY=VALUE
  std::uint64_t seed = 1;
  double fps = 60.0;  // frame i is taken at i / fps seconds
};
void AddSensorOptions(CLI::App* app, SensorOptions* options);
// The profile with the overrides applied; InputError naming the option otherwise.
sim::SensorProfile ResolveSensor(const SensorOptions& options);

// "A,B,..." -> exactly count numbers; InputError naming the option otherwise.
std::vector<double> ParseNumberList(const std::string& text, size_t count,
                                    const std::string& option);
// "X,Y,Z" -> vector.
Eigen::Vector3d ParseTriple(const std::string& text, const std::string& option);
// "X,Y,Z" in degrees (the --*-rotation-deg options) -> radians.
Eigen::Vector3d ParseDegreesTriple(const std::string& text, const std::string& option);

struct RenderFrame {
  std::string pose_name;
  sim::SceneState scene;
};

struct RenderJob {
  std::string mesh_path;
  const sim::HandRig* rig = nullptr;
  sim::CameraIntrinsics intrinsics;
  std::vector<RenderFrame> frames;
  int threads = 1;
  sim::SensorProfile sensor;
  std::uint64_t seed = 1;
  double fps = 60.0;
  // Set for a moving scene (handloop render --scenario): frame i is captured from
  // scene_at around time i / fps, exactly as the closed loop captures it; frames[i]
  // then holds the scene at that time (for frames.jsonl).
  sim::SimulatedCamera::SceneAt scene_at;
  // A scenario's faults (sim/faults.h), applied to scene_at's frames as the loop does.
  std::vector<sim::Fault> faults;
  bool contact_sheet = false;  // also write contact_sheet.png: every preview, captioned
  bool sensor_sheet = false;   // also write sensor_sheet.png: frame 0 through each profile
};

// Writes per frame, into the staged directory: depth/NNNNNN.png (16-bit mm, what the
// sensor delivers; absent for a dropped frame), depth_ideal/NNNNNN.png (the exact
// render), labels/NNNNNN.png, preview/NNNNNN.png, amplitude/NNNNNN.png (16-bit,
// kAmplitudeScale per unit) and amplitude/NNNNNN_status.png (what was dropped, and
// why), and frames.jsonl (one JSON object per frame, with the sensor profile); plus
// contact_sheet.png and sensor_sheet.png if asked.
void WriteRenderJob(const RenderJob& job, const StagedDirectory& output);

// amplitude/NNNNNN.png holds round(amplitude * kAmplitudeScale), saturated at 65535.
inline constexpr double kAmplitudeScale = 10000.0;

}  // namespace handloop::cli

#endif  // HANDLOOP_TOOLS_CLI_RENDER_JOB_H_

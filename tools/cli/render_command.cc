// handloop render and handloop demo: render posed hands to depth, labels and previews.
#include <filesystem>
#include <iostream>

#include "sim/hand_pose.h"
#include "sim/input_error.h"
#include "sim/motion.h"
#include "sim/scenario.h"
#include "sim/scenario_rig.h"
#include "tools/cli/commands.h"
#include "tools/cli/render_job.h"

namespace handloop::cli {
namespace {

// The default right hand: from the source tree when run from a build, else installed.
std::string DefaultMeshPath() {
  const std::filesystem::path source =
      std::filesystem::path(HANDLOOP_SOURCE_MESH_DIR) / "hand_right.glb";
  if (std::filesystem::exists(source)) return source.string();
  return (std::filesystem::path(HANDLOOP_INSTALLED_MESH_DIR) / "hand_right.glb").string();
}

struct SceneOptions {
  std::string position_mm = "0,50,400";  // wrist below the centre: the hand is centred
  std::string rotation_deg = "0,0,0";
  double wall_mm = 0.0;
  std::vector<std::string> spheres;
  int threads = 1;
  bool overwrite = false;
  std::string out;
};

void AddSceneOptions(CLI::App* app, SceneOptions* options) {
  app->add_option("--position-mm", options->position_mm, "Wrist position in the world, X,Y,Z")
      ->capture_default_str();
  app->add_option("--rotation-deg", options->rotation_deg,
                  "Hand orientation in the world, Euler RX,RY,RZ (R = Rz Ry Rx)")
      ->capture_default_str();
  app->add_option("--wall-mm", options->wall_mm,
                  "Add a background plane facing the camera at this world z (0 = none)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--sphere", options->spheres,
                  "Add an occluding sphere X,Y,Z,R in mm (repeatable)");
  app->add_option("--threads", options->threads, "Render threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app->add_flag("--overwrite", options->overwrite, "Replace an existing output directory");
  app->add_option("--out", options->out, "Output directory")->required();
}

std::vector<sim::Primitive> ScenePrimitives(const SceneOptions& options) {
  std::vector<sim::Primitive> primitives;
  if (options.wall_mm > 0.0) {
    sim::Primitive wall;
    wall.type = sim::Primitive::Type::kPlane;
    wall.center = Eigen::Vector3d(0, 0, options.wall_mm);
    wall.normal = -Eigen::Vector3d::UnitZ();
    wall.object_id = sim::kObjectBackground;
    primitives.push_back(wall);
  }
  for (const std::string& text : options.spheres) {
    const std::vector<double> values = ParseNumberList(text, 4, "--sphere");
    sim::Primitive sphere;
    sphere.type = sim::Primitive::Type::kSphere;
    sphere.center = Eigen::Vector3d(values[0], values[1], values[2]);
    sphere.radius = values[3];
    if (!(sphere.radius > 0.0))
      throw sim::InputError("--sphere '" + text + "': radius must be > 0");
    primitives.push_back(sphere);
  }
  return primitives;
}

sim::HandPose PlacedPose(const sim::HandPose& articulation, const SceneOptions& options) {
  sim::HandPose pose = articulation;
  const Eigen::Vector3d position = ParseTriple(options.position_mm, "--position-mm");
  const Eigen::Vector3d rotation = ParseDegreesTriple(options.rotation_deg, "--rotation-deg");
  for (int i = 0; i < 3; ++i) {
    pose.dofs[i] = position[i];
    pose.dofs[3 + i] = rotation[i];
  }
  return pose;
}

RenderJob MakeJob(const sim::HandRig& rig, const RigOptions& rig_options,
                  const CameraOptions& camera, const SceneOptions& scene,
                  const sim::SensorProfile& sensor, const SensorOptions& sensor_options) {
  RenderJob job;
  job.sensor = sensor;
  job.seed = sensor_options.seed;
  job.fps = sensor_options.fps;
  job.mesh_path = rig_options.mesh_path;
  job.rig = &rig;
  job.intrinsics = camera.intrinsics;
  job.threads = scene.threads;
  return job;
}

RenderFrame MakeFrame(const std::string& pose_name, const sim::HandPose& articulation,
                      const CameraOptions& camera, const SceneOptions& scene) {
  RenderFrame frame;
  frame.pose_name = pose_name;
  frame.scene.hand_pose = PlacedPose(articulation, scene);
  frame.scene.camera_from_world = CameraFromWorld(camera);
  frame.scene.primitives = ScenePrimitives(scene);
  return frame;
}

int RunJob(RenderJob job, const SceneOptions& scene) {
  StagedDirectory output(scene.out, scene.overwrite);
  WriteRenderJob(job, output);
  output.Commit();
  std::cout << "wrote " << job.frames.size() << (job.frames.size() == 1 ? " frame" : " frames")
            << " to " << scene.out << "\n";
  return kExitOk;
}

// handloop render --scenario: the frames RunScenario (sim/harness.cc) would give the
// tracker, with the same camera, seed, frame indices, times and scene.
int RenderScenario(const CLI::App& app, const std::string& file, const SceneOptions& scene) {
  for (const CLI::Option* option : app.get_options()) {
    const std::string name = option->get_name();
    if (option->count() == 0 || name == "--scenario" || name == "--out" || name == "--threads" ||
        name == "--overwrite") {
      continue;
    }
    throw sim::InputError(name +
                          " with --scenario: the scenario sets the hand, camera, sensor "
                          "and motion (only --out, --threads and --overwrite apply)");
  }
  const sim::Scenario scenario = sim::LoadScenario(file);
  const sim::HandRig rig = sim::BuildScenarioRig(scenario.hand);
  const sim::ScenarioScene motion(scenario);
  RenderJob job;
  job.sensor = scenario.sensor.profile;
  job.seed = scenario.seed;
  job.fps = scenario.fps;
  job.mesh_path = scenario.hand.mesh_file.empty()
                      ? std::string("generated from the scenario's hand")
                      : scenario.hand.mesh_file.string();
  job.rig = &rig;
  job.intrinsics = scenario.camera.intrinsics;
  job.threads = scene.threads;
  job.scene_at = [motion](double time) { return motion.At(time); };
  job.faults = scenario.faults;
  for (int i = 0; i < scenario.FrameCount(); ++i) {
    sim::SceneState at = motion.At(scenario.FrameTime(i));
    sim::ApplySceneFaults(scenario.faults, i, &at);
    job.frames.push_back({scenario.name, at});
  }
  return RunJob(std::move(job), scene);
}

}  // namespace

Command AddRenderCommand(CLI::App& parent) {
  struct Options {
    RigOptions rig;
    CameraOptions camera;
    SceneOptions scene;
    SensorOptions sensor;
    std::string pose = "open";
    std::vector<std::string> dofs;
    int frames = 1;
    std::string scenario;
  };
  auto options = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "render",
      "Render a posed hand through the sensor model: 16-bit depth as the camera delivers it, "
      "the exact depth, part labels, amplitude, a shaded preview and frames.jsonl. With "
      "--scenario, the scenario's frames exactly as the closed loop captures them (a "
      "recording for handloop track)");
  AddRigOptions(app, &options->rig, false);
  app->add_option("--scenario", options->scenario,
                  "Render this scenario's sequence (its hand, camera path, sensor, seed, scene and "
                  "motion; only --out, --threads and --overwrite apply)");
  app->add_option("--pose", options->pose, "Named pose")->capture_default_str();
  app->add_option(
      "--dof", options->dofs,
      "Set one DOF, NAME=VALUE in degrees (mm for global_t*), after --pose (repeatable); "
      "values outside the anatomical limits are refused");
  app->add_option("--frames", options->frames, "Number of frames (the same static scene)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  AddCameraOptions(app, &options->camera);
  AddSceneOptions(app, &options->scene);
  AddSensorOptions(app, &options->sensor);
  return {app, [options, app] {
            if (!options->scenario.empty())
              return RenderScenario(*app, options->scenario, options->scene);
            if (options->rig.mesh_path.empty()) {
              throw sim::InputError("--mesh is required (or --scenario FILE)");
            }
            // Validate every input before anything is written.
            const sim::SensorProfile sensor = ResolveSensor(options->sensor);
            sim::HandPose articulation = sim::NamedPoseOrThrow(options->pose);
            for (const std::string& assignment : options->dofs) {
              const size_t equals = assignment.find('=');
              if (equals == std::string::npos) {
                throw sim::InputError("--dof '" + assignment + "': expected NAME=VALUE");
              }
              sim::SetDofFromText(assignment.substr(0, equals), assignment.substr(equals + 1),
                                  &articulation);
            }
            const sim::HandRig rig = LoadRig(options->rig);
            RenderJob job = MakeJob(rig, options->rig, options->camera, options->scene, sensor,
                                    options->sensor);
            job.frames.assign(options->frames, MakeFrame(options->pose, articulation,
                                                         options->camera, options->scene));
            return RunJob(std::move(job), options->scene);
          }};
}

Command AddDemoCommand(CLI::App& parent) {
  struct Options {
    RigOptions rig;
    CameraOptions camera;
    SceneOptions scene;
    SensorOptions sensor;
  };
  auto options = std::make_shared<Options>();
  options->rig.mesh_path = DefaultMeshPath();
  options->scene.out = "out/demo";
  options->scene.wall_mm = 650.0;
  CLI::App* app = parent.add_subcommand(
      "demo", "Render the default hand in every named pose, one frame each, in front of a wall");
  AddRigOptions(app, &options->rig, false);
  AddCameraOptions(app, &options->camera);
  AddSceneOptions(app, &options->scene);
  AddSensorOptions(app, &options->sensor);
  app->get_option("--out")->required(false)->capture_default_str();
  app->get_option("--mesh")->capture_default_str();
  app->get_option("--wall-mm")->capture_default_str();
  return {app, [options] {
            const sim::SensorProfile sensor = ResolveSensor(options->sensor);
            const sim::HandRig rig = LoadRig(options->rig);
            RenderJob job = MakeJob(rig, options->rig, options->camera, options->scene, sensor,
                                    options->sensor);
            job.contact_sheet = true;
            job.sensor_sheet = true;
            for (const std::string& name : sim::NamedPoseNames()) {
              job.frames.push_back(
                  MakeFrame(name, sim::NamedPoseOrThrow(name), options->camera, options->scene));
            }
            return RunJob(std::move(job), options->scene);
          }};
}

}  // namespace handloop::cli

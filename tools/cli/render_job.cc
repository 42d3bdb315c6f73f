#include "tools/cli/render_job.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "sim/input_error.h"
#include "sim/png_files.h"
#include "sim/preview.h"
#include "sim/rig_io.h"
#include "sim/simulated_camera.h"
#include "tools/cli/text_files.h"

namespace handloop::cli {
namespace {

constexpr double kDegree = M_PI / 180.0;

std::string FrameFileName(int frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.png", frame);
  return name;
}

// Level 1: fast, and still far smaller than stored rows.
void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  WriteTextFile(path, sim::EncodePng(image, 1));
}

nlohmann::json PoseJson(const std::string& name, const sim::HandPose& pose) {
  nlohmann::json dofs = nlohmann::json::object();
  for (int dof = 0; dof < sim::kNumDofs; ++dof) {
    dofs[std::string(sim::GetDofInfo(dof).name)] = pose.dofs[dof];
  }
  return {{"name", name}, {"dofs", dofs}};
}

nlohmann::json MatrixJson(const Eigen::Isometry3d& transform) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    rows.push_back({transform(r, 0), transform(r, 1), transform(r, 2), transform(r, 3)});
  }
  return rows;
}

nlohmann::json FrameJson(const RenderJob& job, int index, const sim::CapturedFrame& captured) {
  const RenderFrame& frame = job.frames[index];
  const sim::FrameGroundTruth& truth = captured.truth;
  nlohmann::json keypoints_camera = nlohmann::json::array();
  nlohmann::json keypoints_pixels = nlohmann::json::array();
  for (int k = 0; k < sim::kNumKeypoints; ++k) {
    const Eigen::Vector3d& p = truth.keypoints_camera[k];
    keypoints_camera.push_back({p.x(), p.y(), p.z()});
    keypoints_pixels.push_back({truth.keypoints_pixels[k].x(), truth.keypoints_pixels[k].y()});
  }
  const sim::CameraIntrinsics& in = job.intrinsics;
  const bool delivered = captured.sensor.delivered;
  const std::string name = FrameFileName(index);
  return {{"frame", index},
          {"time", index / job.fps},
          {"timestamp", captured.sensor.timestamp},
          {"delivered", delivered},
          {"depth", delivered ? nlohmann::json("depth/" + name) : nlohmann::json()},
          {"depth_ideal", "depth_ideal/" + name},
          {"amplitude", delivered ? nlohmann::json("amplitude/" + name) : nlohmann::json()},
          {"amplitude_scale", kAmplitudeScale},
          {"labels", "labels/" + name},
          {"preview", "preview/" + name},
          {"sensor", nlohmann::json::parse(sim::SensorProfileJson(job.sensor))},
          {"seed", job.seed},
          {"mesh", job.mesh_path},
          {"units", "mm, rad; keypoints in the common 21-point order"},
          {"pose_world", PoseJson(frame.pose_name, frame.scene.hand_pose)},
          {"camera_from_world", MatrixJson(frame.scene.camera_from_world)},
          {"intrinsics",
           {{"width", in.width},
            {"height", in.height},
            {"fx", in.fx},
            {"fy", in.fy},
            {"cx", in.cx},
            {"cy", in.cy}}},
          {"keypoints_camera_mm", keypoints_camera},
          {"keypoints_pixels", keypoints_pixels}};
}

// Previews side by side, four to a row, each captioned with its pose name.
cv::Mat ContactSheet(const std::vector<cv::Mat>& previews, const std::vector<std::string>& names) {
  constexpr int kColumns = 4;
  const int rows = (static_cast<int>(previews.size()) + kColumns - 1) / kColumns;
  const cv::Size cell = previews.front().size();
  cv::Mat sheet(rows * cell.height, kColumns * cell.width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (size_t i = 0; i < previews.size(); ++i) {
    const cv::Rect where((i % kColumns) * cell.width, (i / kColumns) * cell.height, cell.width,
                         cell.height);
    previews[i].copyTo(sheet(where));
    cv::putText(sheet, names[i], where.tl() + cv::Point(6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  return sheet;
}

// Frame 0 through every built-in profile, side by side: depth colour-mapped over the
// frame's hand depth range, and below it what the sensor dropped.
cv::Mat SensorSheet(const RenderJob& job) {
  std::vector<cv::Mat> columns;
  for (const std::string& name : sim::BuiltInSensorProfiles()) {
    const sim::SensorProfile profile = sim::LoadSensorProfile(name);
    sim::SimulatedCamera camera(*job.rig, job.intrinsics, profile.parameters, job.seed,
                                job.threads);
    sim::CapturedFrame captured;
    // A profile with frame drops may drop frame 0: take the first delivered one.
    for (std::uint32_t index = 0; index < 100; ++index) {
      camera.Capture(job.frames.front().scene, index, index / job.fps, &captured);
      if (captured.sensor.delivered) break;
    }
    cv::Mat depth = sim::ColorizeDepth(captured.sensor.depth, 300.0, 750.0);
    cv::Mat status = sim::MakeStatusImage(captured.sensor);
    cv::putText(depth, name + ": depth 300-750 mm", cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX,
                0.45, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    cv::putText(status, name + ": dropped pixels", cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    cv::Mat column;
    cv::vconcat(depth, status, column);
    columns.push_back(column);
  }
  cv::Mat sheet;
  cv::hconcat(columns, sheet);
  return sheet;
}

cv::Mat AmplitudeImage(const cv::Mat& amplitude) {
  cv::Mat scaled;
  amplitude.convertTo(scaled, CV_16U, kAmplitudeScale);  // rounds and saturates
  return scaled;
}

}  // namespace

void AddRigOptions(CLI::App* app, RigOptions* options, bool mesh_required) {
  auto* mesh =
      app->add_option("--mesh", options->mesh_path, "Skinned hand mesh (glTF, FBX, Collada, ...)");
  if (mesh_required) mesh->required();
  app->add_option("--side", options->side, "left or right (default: from the file's names)")
      ->check(CLI::IsMember({"left", "right"}));
  app->add_option("--units", options->units, "Mesh units m, cm or mm (default: detected)")
      ->check(CLI::IsMember({"m", "cm", "mm"}));
  app->add_option("--joint-map", options->joint_map, "YAML file mapping bone names to joints");
}

sim::HandRig LoadRig(const RigOptions& options) {
  sim::RigLoadOptions load;
  if (!options.side.empty())
    load.side = options.side == "left" ? sim::Side::kLeft : sim::Side::kRight;
  if (options.units == "m") load.millimetres_per_unit = 1000.0;
  if (options.units == "cm") load.millimetres_per_unit = 10.0;
  if (options.units == "mm") load.millimetres_per_unit = 1.0;
  load.joint_map_file = options.joint_map;
  sim::RigLoadReport report;
  sim::HandRig rig = sim::LoadHandRig(options.mesh_path, load, &report);
  for (const std::string& warning : report.warnings) std::cerr << "warning: " << warning << "\n";
  return rig;
}

void AddCameraOptions(CLI::App* app, CameraOptions* options) {
  sim::CameraIntrinsics& in = options->intrinsics;
  app->add_option("--width", in.width, "Image width in pixels")
      ->capture_default_str()
      ->check(CLI::Range(8, 8192));
  app->add_option("--height", in.height, "Image height in pixels")
      ->capture_default_str()
      ->check(CLI::Range(8, 8192));
  app->add_option("--fx", in.fx, "Focal length x, pixels")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app->add_option("--fy", in.fy, "Focal length y, pixels")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app->add_option("--cx", in.cx, "Principal point x, pixels")->capture_default_str();
  app->add_option("--cy", in.cy, "Principal point y, pixels")->capture_default_str();
  app->add_option("--camera-position-mm", options->position_mm, "Camera centre in the world, X,Y,Z")
      ->capture_default_str();
  app->add_option("--camera-rotation-deg", options->rotation_deg,
                  "Camera orientation in the world, Euler RX,RY,RZ (R = Rz Ry Rx)")
      ->capture_default_str();
}

std::vector<double> ParseNumberList(const std::string& text, size_t count,
                                    const std::string& option) {
  std::vector<double> values;
  std::istringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(value)) break;
    values.push_back(value);
  }
  if (values.size() != count || text.empty() || text.back() == ',') {
    throw sim::InputError(option + ": '" + text + "' is not " + std::to_string(count) +
                          " comma-separated numbers");
  }
  return values;
}

Eigen::Vector3d ParseTriple(const std::string& text, const std::string& option) {
  const std::vector<double> values = ParseNumberList(text, 3, option);
  return {values[0], values[1], values[2]};
}

Eigen::Vector3d ParseDegreesTriple(const std::string& text, const std::string& option) {
  return ParseTriple(text, option) * kDegree;
}

Eigen::Isometry3d CameraFromWorld(const CameraOptions& options) {
  const Eigen::Vector3d position = ParseTriple(options.position_mm, "--camera-position-mm");
  const Eigen::Vector3d rotation =
      ParseDegreesTriple(options.rotation_deg, "--camera-rotation-deg");
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  world_from_camera.linear() = sim::EulerXyzToMatrix(rotation.x(), rotation.y(), rotation.z());
  world_from_camera.translation() = position;
  return world_from_camera.inverse();
}

void AddSensorOptions(CLI::App* app, SensorOptions* options) {
  std::string profiles;
  for (const std::string& name : sim::BuiltInSensorProfiles()) {
    profiles += (profiles.empty() ? "" : ", ") + name;
  }
  app->add_option("--sensor", options->profile,
                  "Sensor profile: " + profiles + ", or a profile YAML file")
      ->capture_default_str();
  app->add_option("--sensor-set", options->settings,
                  "Override one sensor key, KEY=VALUE (repeatable; sim/README.md explains "
                  "each):\n" +
                      sim::SensorKeysHelp());
  app->add_option("--seed", options->seed, "Seed of the sensor's noise")->capture_default_str();
  app->add_option("--fps", options->fps, "Frame rate: frame i is taken at i / fps seconds")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 10000.0));
}

sim::SensorProfile ResolveSensor(const SensorOptions& options) {
  sim::SensorProfile profile = sim::LoadSensorProfile(options.profile);
  for (const std::string& setting : options.settings) {
    const size_t equals = setting.find('=');
    if (equals == std::string::npos) {
      throw sim::InputError("--sensor-set '" + setting + "': expected KEY=VALUE");
    }
    try {
      sim::SetSensorKey(setting.substr(0, equals), setting.substr(equals + 1), &profile);
    } catch (const sim::InputError& error) {
      throw sim::InputError("--sensor-set '" + setting + "': " + error.what());
    }
  }
  return profile;
}

void WriteRenderJob(const RenderJob& job, const StagedDirectory& output) {
  sim::SimulatedCamera camera(*job.rig, job.intrinsics, job.sensor.parameters, job.seed,
                              job.threads);
  const auto depth_dir = output.Subdirectory("depth");
  const auto ideal_dir = output.Subdirectory("depth_ideal");
  const auto labels_dir = output.Subdirectory("labels");
  const auto preview_dir = output.Subdirectory("preview");
  const auto amplitude_dir = output.Subdirectory("amplitude");
  std::ofstream frames(output.path() / "frames.jsonl");
  sim::CapturedFrame captured;
  std::vector<cv::Mat> previews;
  std::vector<std::string> names;
  for (int index = 0; index < static_cast<int>(job.frames.size()); ++index) {
    const std::string name = FrameFileName(index);
    if (job.scene_at) {
      const auto scene_at = [&job, index](double t) {
        sim::SceneState scene = job.scene_at(t);
        sim::ApplySceneFaults(job.faults, index, &scene);
        return scene;
      };
      camera.Capture(scene_at, static_cast<std::uint32_t>(index), index / job.fps, &captured);
      sim::ApplySensorFaults(job.faults, job.seed, index, &captured.sensor);
    } else {
      camera.Capture(job.frames[index].scene, static_cast<std::uint32_t>(index), index / job.fps,
                     &captured);
    }
    if (captured.sensor.delivered) {
      WritePng(depth_dir / name, captured.sensor.depth);
      WritePng(amplitude_dir / name, AmplitudeImage(captured.sensor.amplitude));
      WritePng(amplitude_dir / (name.substr(0, 6) + "_status.png"),
               sim::MakeStatusImage(captured.sensor));
    }
    WritePng(ideal_dir / name, captured.ideal.depth_16u);
    WritePng(labels_dir / name, captured.ideal.labels);
    const cv::Mat preview = sim::MakePreview(captured.ideal);
    WritePng(preview_dir / name, preview);
    frames << FrameJson(job, index, captured).dump() << "\n";
    if (job.contact_sheet) {
      previews.push_back(preview);
      names.push_back(job.frames[index].pose_name);
    }
  }
  if (job.contact_sheet && !previews.empty()) {
    WritePng(output.path() / "contact_sheet.png", ContactSheet(previews, names));
  }
  if (job.sensor_sheet && !job.frames.empty()) {
    WritePng(output.path() / "sensor_sheet.png", SensorSheet(job));
  }
  frames.close();
  if (!frames)
    throw sim::InputError("cannot write '" + (output.path() / "frames.jsonl").string() + "'");
}

}  // namespace handloop::cli

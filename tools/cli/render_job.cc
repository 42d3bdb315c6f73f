#include "tools/cli/render_job.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "sim/input_error.h"
#include "sim/preview.h"
#include "sim/rig_io.h"

namespace handloop::cli {
namespace {

constexpr double kDegree = M_PI / 180.0;

std::string FrameFileName(int frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.png", frame);
  return name;
}

void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  if (!cv::imwrite(path.string(), image)) {
    throw sim::InputError("cannot write '" + path.string() + "'");
  }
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

nlohmann::json FrameJson(const RenderJob& job, int index, const sim::FrameGroundTruth& truth) {
  const RenderFrame& frame = job.frames[index];
  nlohmann::json keypoints_camera = nlohmann::json::array();
  nlohmann::json keypoints_pixels = nlohmann::json::array();
  for (int k = 0; k < sim::kNumKeypoints; ++k) {
    const Eigen::Vector3d& p = truth.keypoints_camera[k];
    keypoints_camera.push_back({p.x(), p.y(), p.z()});
    keypoints_pixels.push_back({truth.keypoints_pixels[k].x(), truth.keypoints_pixels[k].y()});
  }
  const sim::CameraIntrinsics& in = job.intrinsics;
  return {{"frame", index},
          {"depth", "depth/" + FrameFileName(index)},
          {"labels", "labels/" + FrameFileName(index)},
          {"preview", "preview/" + FrameFileName(index)},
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

Eigen::Isometry3d CameraFromWorld(const CameraOptions& options) {
  const Eigen::Vector3d position = ParseTriple(options.position_mm, "--camera-position-mm");
  const Eigen::Vector3d rotation =
      ParseTriple(options.rotation_deg, "--camera-rotation-deg") * kDegree;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  world_from_camera.linear() = sim::EulerXyzToMatrix(rotation.x(), rotation.y(), rotation.z());
  world_from_camera.translation() = position;
  return world_from_camera.inverse();
}

void WriteRenderJob(const RenderJob& job, const StagedDirectory& output) {
  sim::HandFrameRenderer renderer(*job.rig, job.intrinsics, job.threads);
  sim::RenderOutputs outputs;
  outputs.object_ids = true;
  outputs.normals = true;
  const auto depth_dir = output.Subdirectory("depth");
  const auto labels_dir = output.Subdirectory("labels");
  const auto preview_dir = output.Subdirectory("preview");
  std::ofstream frames(output.path() / "frames.jsonl");
  sim::RenderedFrame frame;
  std::vector<cv::Mat> previews;
  std::vector<std::string> names;
  for (int index = 0; index < static_cast<int>(job.frames.size()); ++index) {
    const sim::FrameGroundTruth truth = renderer.Render(job.frames[index].scene, outputs, &frame);
    WritePng(depth_dir / FrameFileName(index), frame.depth_16u);
    WritePng(labels_dir / FrameFileName(index), frame.labels);
    const cv::Mat preview = sim::MakePreview(frame);
    WritePng(preview_dir / FrameFileName(index), preview);
    frames << FrameJson(job, index, truth).dump() << "\n";
    if (job.contact_sheet) {
      previews.push_back(preview);
      names.push_back(job.frames[index].pose_name);
    }
  }
  if (job.contact_sheet && !previews.empty()) {
    WritePng(output.path() / "contact_sheet.png", ContactSheet(previews, names));
  }
  frames.close();
  if (!frames)
    throw sim::InputError("cannot write '" + (output.path() / "frames.jsonl").string() + "'");
}

}  // namespace handloop::cli

#include "sim/internal/html_snapshots.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <opencv2/imgproc.hpp>

#include "sim/faults.h"
#include "sim/internal/html_text.h"
#include "sim/internal/png_writer.h"
#include "sim/preview.h"

namespace handloop::sim::internal {
namespace {

// BGR.
const cv::Scalar kTruthColour(60, 220, 60);
const cv::Scalar kEstimateColour(40, 40, 255);
const cv::Scalar kOutline(20, 20, 20);

// DESIGN.md keypoint order: 0 wrist, then 4 joints per finger from the thumb on.
void DrawSkeleton(const CameraIntrinsics& intrinsics,
                  const std::array<Eigen::Vector3d, kNumKeypoints>& keypoints,
                  const cv::Scalar& colour, cv::Mat* image) {
  std::array<cv::Point2d, kNumKeypoints> pixels;
  std::array<bool, kNumKeypoints> visible;
  for (int k = 0; k < kNumKeypoints; ++k) {
    visible[k] = keypoints[k].z() > 1.0 && keypoints[k].allFinite();
    if (!visible[k]) continue;
    const Eigen::Vector2d pixel = intrinsics.Project(keypoints[k]);
    // Clamp far-off points so the drawing stays within integer range.
    pixels[k] = {std::clamp(pixel.x(), -1e4, 1e4), std::clamp(pixel.y(), -1e4, 1e4)};
  }
  // Sub-pixel positions: 4 fractional bits.
  const auto fixed = [](const cv::Point2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x * 16)),
                     static_cast<int>(std::lround(p.y * 16)));
  };
  // A dark outline first, so both skeletons stand out on any depth colour.
  for (const bool outline : {true, false}) {
    const cv::Scalar& ink = outline ? kOutline : colour;
    for (int finger = 0; finger < 5; ++finger) {
      int from = 0;
      for (int joint = 0; joint < 4; ++joint) {
        const int to = 1 + 4 * finger + joint;
        if (visible[from] && visible[to]) {
          cv::line(*image, fixed(pixels[from]), fixed(pixels[to]), ink, outline ? 3 : 1,
                   cv::LINE_AA, 4);
        }
        from = to;
      }
    }
    for (int k = 0; k < kNumKeypoints; ++k) {
      if (visible[k]) {
        cv::circle(*image, fixed(pixels[k]), (outline ? 3 : 2) * 16, ink, cv::FILLED, cv::LINE_AA,
                   4);
      }
    }
  }
}

}  // namespace

FrameRecapturer::FrameRecapturer(const Scenario& scenario, const HandRig& rig, int threads)
    : scenario_(scenario),
      scene_(scenario),
      camera_(rig, scenario.camera.intrinsics, scenario.sensor.profile.parameters, scenario.seed,
              threads) {}

const CapturedFrame& FrameRecapturer::Capture(int frame) {
  const auto scene_at = [this, frame](double t) {
    SceneState scene = scene_.At(t);
    ApplySceneFaults(scenario_.faults, frame, &scene);
    return scene;
  };
  camera_.Capture(scene_at, static_cast<std::uint32_t>(frame), scenario_.FrameTime(frame),
                  &captured_);
  ApplySensorFaults(scenario_.faults, scenario_.seed, frame, &captured_.sensor);
  return captured_;
}

std::vector<int> WorstFrames(const ScenarioMetrics& metrics, int count, int separation) {
  std::vector<int> scored;
  for (size_t i = 0; i < metrics.frames.size(); ++i) {
    if (metrics.frames[i].scored) scored.push_back(static_cast<int>(i));
  }
  std::stable_sort(scored.begin(), scored.end(), [&metrics](int a, int b) {
    return metrics.frames[a].tip_error_mm > metrics.frames[b].tip_error_mm;
  });
  std::vector<int> chosen;
  for (const int frame : scored) {
    if (static_cast<int>(chosen.size()) == count) break;
    const bool near = std::any_of(chosen.begin(), chosen.end(),
                                  [&](int other) { return std::abs(other - frame) < separation; });
    if (!near) chosen.push_back(frame);
  }
  return chosen;
}

const std::array<Eigen::Vector3d, kNumKeypoints>* ScoredEstimate(const ScenarioRun& run,
                                                                 int frame) {
  for (int i = std::min<int>(frame, static_cast<int>(run.frames.size()) - 1); i >= 0; --i) {
    const FrameRecord& record = run.frames[i];
    if (record.tracked && record.output.has_pose) return &record.output.keypoints;
  }
  return nullptr;
}

cv::Mat DrawSnapshot(const cv::Mat& depth_16u, const CameraIntrinsics& intrinsics,
                     const std::array<Eigen::Vector3d, kNumKeypoints>& truth,
                     const std::array<Eigen::Vector3d, kNumKeypoints>* estimate,
                     const std::string& label) {
  // Colour range around the hand: red at its nearest point, blue well behind it.
  double near_mm = 1e9;
  double far_mm = -1e9;
  auto extend = [&](const std::array<Eigen::Vector3d, kNumKeypoints>& keypoints) {
    for (const Eigen::Vector3d& keypoint : keypoints) {
      if (!std::isfinite(keypoint.z())) continue;  // recorded: not annotated
      near_mm = std::min(near_mm, keypoint.z());
      far_mm = std::max(far_mm, keypoint.z());
    }
  };
  extend(truth);
  if (!(near_mm < 1e8) && estimate != nullptr) extend(*estimate);
  if (!(near_mm < 1e8)) near_mm = far_mm = 400.0;
  near_mm = std::max(1.0, near_mm - 30.0);
  far_mm = std::max(near_mm + 100.0, far_mm + 80.0);
  // Dimmed, so the skeletons stand out.
  cv::Mat image = ColorizeDepth(depth_16u, near_mm, far_mm) * 0.7;
  DrawSkeleton(intrinsics, truth, kTruthColour, &image);
  if (estimate != nullptr) DrawSkeleton(intrinsics, *estimate, kEstimateColour, &image);
  const cv::Size text = cv::getTextSize(label, cv::FONT_HERSHEY_PLAIN, 0.8, 1, nullptr);
  cv::rectangle(image, cv::Rect(0, 0, std::min(image.cols, text.width + 6), text.height + 7),
                cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(image, label, cv::Point(3, text.height + 3), cv::FONT_HERSHEY_PLAIN, 0.8,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return image;
}

namespace {

// A snapshot of one frame of a result, drawn over the depth the tracker saw.
Snapshot DrawFrame(const ScenarioResult& result, int frame, const cv::Mat& depth,
                   const CameraIntrinsics& intrinsics) {
  const FrameRecord& record = result.run.frames.at(frame);
  const FrameScore& score = result.metrics.frames.at(frame);
  Snapshot snapshot;
  snapshot.frame = frame;
  snapshot.time_s = record.time_s;
  snapshot.tip_error_mm = score.scored ? score.tip_error_mm : std::nan("");
  snapshot.status = record.tracked ? record.output.status : "not tracked";
  snapshot.pose_held = record.tracked && !record.output.has_pose;
  const std::string error =
      score.scored ? "  tip " + Fixed(snapshot.tip_error_mm, 1) + " mm  " : "  ";
  const std::string label = "frame " + std::to_string(frame) + "  t " + Fixed(record.time_s, 3) +
                            " s" + error + snapshot.status;
  const cv::Mat image =
      DrawSnapshot(depth, intrinsics, record.truth, ScoredEstimate(result.run, frame), label);
  // Level 6: the report embeds these, so size matters more than the milliseconds.
  const std::string png = internal::EncodePng(image, 6);
  snapshot.png.assign(png.begin(), png.end());
  return snapshot;
}

}  // namespace

std::vector<Snapshot> MakeSnapshots(const Scenario& scenario, const HandRig& rig,
                                    const ScenarioResult& result, const std::vector<int>& frames,
                                    int threads) {
  std::vector<Snapshot> snapshots;
  if (frames.empty()) return snapshots;
  FrameRecapturer recapturer(scenario, rig, threads);
  for (const int frame : frames) {
    const CapturedFrame& captured = recapturer.Capture(frame);
    // A faulty frame of another size (sim/faults.h) is shown at the camera's.
    const CameraIntrinsics& intrinsics = scenario.camera.intrinsics;
    const cv::Size size(intrinsics.width, intrinsics.height);
    cv::Mat depth = captured.sensor.depth;
    if (depth.empty()) {
      depth = cv::Mat::zeros(size, CV_16UC1);
    } else if (depth.size() != size) {
      cv::resize(captured.sensor.depth, depth, size, 0.0, 0.0, cv::INTER_NEAREST);
    }
    snapshots.push_back(DrawFrame(result, frame, depth, intrinsics));
    snapshots.back().truth_matches =
        captured.truth.keypoints_camera == result.run.frames.at(frame).truth;
  }
  return snapshots;
}

std::vector<Snapshot> MakeRecordedSnapshots(const Recording& recording,
                                            const ScenarioResult& result,
                                            const std::vector<int>& frames) {
  std::vector<Snapshot> snapshots;
  for (const int frame : frames) {
    const RecordedFrame& recorded = recording.frames.at(frame);
    const cv::Mat depth = recorded.depth ? ReadRecordedDepth(*recorded.depth, recording.intrinsics)
                                         : cv::Mat::zeros(recording.intrinsics.height,
                                                          recording.intrinsics.width, CV_16UC1);
    snapshots.push_back(DrawFrame(result, frame, depth, recording.intrinsics));
  }
  return snapshots;
}

std::vector<int> SpreadFrames(const ScenarioRun& run, int count) {
  std::vector<int> tracked;
  for (const FrameRecord& record : run.frames) {
    if (record.tracked) tracked.push_back(record.frame);
  }
  std::vector<int> chosen;
  if (tracked.empty() || count <= 0) return chosen;
  const int n = static_cast<int>(tracked.size());
  for (int i = 0; i < std::min(count, n); ++i) {
    const int index = count == 1 || n == 1 ? 0 : i * (n - 1) / (std::min(count, n) - 1);
    if (chosen.empty() || chosen.back() != tracked[index]) chosen.push_back(tracked[index]);
  }
  return chosen;
}

}  // namespace handloop::sim::internal

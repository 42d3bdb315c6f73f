// The harness's view of a tracker: one depth frame in, keypoints and a status out.
//
// This is the whole contract between the closed loop (sim/harness.h) and a tracker.
// It carries the sensor's depth image, the camera intrinsics and the timestamp, and
// nothing else: no ground truth, no scene, no frame index. sim/ never includes a
// tracker's headers; an adapter (tools/adapter/tracker_adapter.h for the real one)
// implements this interface on the tracker's side.
#ifndef HANDLOOP_SIM_TRACKER_INTERFACE_H_
#define HANDLOOP_SIM_TRACKER_INTERFACE_H_

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/camera.h"
#include "sim/hand_skeleton.h"
#include "sim/scenario.h"

namespace handloop::sim {

// Statuses a tracker reports; the harness counts `lost` frames as lost and anything
// else as having a current estimate.
inline constexpr const char* kStatusTracking = "tracking";
inline constexpr const char* kStatusLost = "lost";
inline constexpr const char* kStatusReinitialized = "reinitialized";

struct TrackerOutput {
  // DESIGN.md keypoint order (the simulator's), camera frame, millimetres. Must be
  // finite whenever has_pose is true.
  std::array<Eigen::Vector3d, kNumKeypoints> keypoints;
  std::string status = kStatusLost;  // kStatusTracking, kStatusLost or kStatusReinitialized
  bool has_pose = false;             // false until the tracker has produced any pose
  // Optional: the tracker's own pose parameters by name (the real tracker: its 26 DOFs,
  // mm and radians, named as DESIGN.md's), written to frames.jsonl with a pose. Not
  // scored (the keypoints are) and not hashed (the keypoints follow from it).
  std::vector<std::pair<std::string, double>> pose;
  // Wall-clock milliseconds: not deterministic, never hashed, never gating by default.
  double total_ms = 0.0;
  std::map<std::string, double> stage_ms;  // keys: StageNames()
  // Deterministic work counters of this frame: the same on every run and thread
  // count. Keys: CounterNames().
  std::map<std::string, std::int64_t> counters;
};

class TrackerUnderTest {
 public:
  virtual ~TrackerUnderTest() = default;

  // One delivered frame, in capture order. depth: CV_16UC1 of the intrinsics' size,
  // millimetres of z, 0 (or a DepthSense code) = no measurement; timestamp_s as the
  // camera reports it. Dropped frames are never passed. May throw for a frame it
  // cannot take (the run then stops with that error).
  virtual TrackerOutput Track(const cv::Mat& depth, double timestamp_s) = 0;

  // The names every output's stage_ms and counters hold, known before the first frame
  // so the harness can check criteria before running.
  virtual std::vector<std::string> StageNames() const = 0;
  virtual std::vector<std::string> CounterNames() const = 0;

  // A line describing the tracker and its configuration, for reports.
  virtual std::string Description() const = 0;
};

// What a factory needs to build the tracker for one scenario run.
struct TrackerRequest {
  CameraIntrinsics intrinsics;
  std::string scenario_file;                     // for messages
  std::map<std::string, std::string> overrides;  // the scenario's `tracker` map
  std::map<std::string, SourceLocation> override_lines;
  // KEY=VALUE pairs from the command line (--tracker), applied after the scenario's.
  std::vector<std::string> command_line_overrides;
  int threads = 1;  // the tracker's own threads; an explicit `threads` key wins
};

// Builds a fresh tracker per run. Throws InputError for overrides it refuses, naming
// the file and line (or the --tracker option) and the key.
using TrackerFactory = std::function<std::unique_ptr<TrackerUnderTest>(const TrackerRequest&)>;

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_TRACKER_INTERFACE_H_

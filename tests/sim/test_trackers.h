// Test-only trackers for the harness's self-tests. None of them is ever used for a
// verdict of the real tracker.
//  - OracleTracker: returns the ground truth. It gets the truth through its own
//    constructor (the scenario and rig, from the test), never through the interface,
//    which carries none: with it every error must be exactly 0.
//  - FrozenTracker: returns its first output forever (large errors on any motion).
//  - DepthCentroidTracker: every keypoint at the back-projected centroid of the valid
//    depth, so its output (and hash) depends on every pixel the sensor delivers.
//  - ScriptedStatusTracker: the oracle's keypoints with statuses from a script.
#ifndef HANDLOOP_TESTS_SIM_TEST_TRACKERS_H_
#define HANDLOOP_TESTS_SIM_TEST_TRACKERS_H_

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/motion.h"
#include "sim/skinning.h"
#include "sim/tracker_interface.h"

namespace handloop::sim::testing {

// oracle: returns the ground truth; for harness self-tests only, never used by verdicts.
class OracleTracker : public TrackerUnderTest {
 public:
  // The timestamps it is given must be the true frame times (no timestamp jitter).
  OracleTracker(const HandRig& rig, const Scenario& scenario) : rig_(rig), scene_(scenario) {}

  TrackerOutput Track(const cv::Mat&, double timestamp_s) override {
    const SceneState scene = scene_.At(timestamp_s);
    TrackerOutput output;
    output.keypoints = Keypoints(PoseSkeleton(rig_, scene.hand_pose, scene.camera_from_world));
    output.status = kStatusTracking;
    output.has_pose = true;
    output.counters = {{"calls", ++calls_}};
    return output;
  }
  std::vector<std::string> StageNames() const override { return {}; }
  std::vector<std::string> CounterNames() const override { return {"calls"}; }
  std::string Description() const override { return "oracle (test only)"; }
  int calls() const { return static_cast<int>(calls_); }

 private:
  const HandRig& rig_;
  ScenarioScene scene_;
  std::int64_t calls_ = 0;
};

// Returns the first output of the tracker it wraps, forever.
class FrozenTracker : public TrackerUnderTest {
 public:
  explicit FrozenTracker(std::unique_ptr<TrackerUnderTest> first) : first_(std::move(first)) {}
  TrackerOutput Track(const cv::Mat& depth, double timestamp_s) override {
    if (!frozen_) frozen_ = first_->Track(depth, timestamp_s);
    return *frozen_;
  }
  std::vector<std::string> StageNames() const override { return first_->StageNames(); }
  std::vector<std::string> CounterNames() const override { return first_->CounterNames(); }
  std::string Description() const override { return "frozen (test only)"; }

 private:
  std::unique_ptr<TrackerUnderTest> first_;
  std::optional<TrackerOutput> frozen_;
};

class DepthCentroidTracker : public TrackerUnderTest {
 public:
  explicit DepthCentroidTracker(const CameraIntrinsics& intrinsics) : intrinsics_(intrinsics) {}
  TrackerOutput Track(const cv::Mat& depth, double) override {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::int64_t valid = 0;
    for (int v = 0; v < depth.rows; ++v) {
      for (int u = 0; u < depth.cols; ++u) {
        const std::uint16_t z = depth.at<std::uint16_t>(v, u);
        if (z == 0 || z > 30000) continue;
        sum += intrinsics_.RayDirection(u, v) * z;
        ++valid;
      }
    }
    TrackerOutput output;
    output.has_pose = valid > 0;
    output.status = valid > 0 ? kStatusTracking : kStatusLost;
    output.keypoints.fill(valid > 0 ? Eigen::Vector3d(sum / valid) : Eigen::Vector3d::Zero());
    output.counters = {{"valid_pixels", valid}};
    output.stage_ms = {{"scan", 0.0}};
    return output;
  }
  std::vector<std::string> StageNames() const override { return {"scan"}; }
  std::vector<std::string> CounterNames() const override { return {"valid_pixels"}; }
  std::string Description() const override { return "depth centroid (test only)"; }

 private:
  CameraIntrinsics intrinsics_;
};

// The oracle's keypoints, with call i's status from the script ('t' tracking, 'l'
// lost, 'r' reinitialized, 'n' lost without any pose yet) and tracking after it.
class ScriptedStatusTracker : public TrackerUnderTest {
 public:
  ScriptedStatusTracker(const HandRig& rig, const Scenario& scenario, std::string script)
      : oracle_(rig, scenario), script_(std::move(script)) {}
  TrackerOutput Track(const cv::Mat& depth, double timestamp_s) override {
    TrackerOutput output = oracle_.Track(depth, timestamp_s);
    const char code = call_ < script_.size() ? script_[call_] : 't';
    ++call_;
    output.status = code == 'l' || code == 'n' ? kStatusLost
                    : code == 'r'              ? kStatusReinitialized
                                               : kStatusTracking;
    output.has_pose = code != 'n';
    return output;
  }
  std::vector<std::string> StageNames() const override { return {}; }
  std::vector<std::string> CounterNames() const override { return oracle_.CounterNames(); }
  std::string Description() const override { return "scripted statuses (test only)"; }

 private:
  OracleTracker oracle_;
  std::string script_;
  size_t call_ = 0;
};

}  // namespace handloop::sim::testing

#endif  // HANDLOOP_TESTS_SIM_TEST_TRACKERS_H_

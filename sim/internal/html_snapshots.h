// The snapshots of the HTML report (sim/harness_html.h): the worst frames of a run,
// re-simulated and drawn. A frame's sensor depth is a pure function of the scenario,
// its seed and the frame index, so the report keeps no images: FrameRecapturer
// captures a frame again exactly as the closed loop (sim/harness.cc) did.
#ifndef HANDLOOP_SIM_INTERNAL_HTML_SNAPSHOTS_H_
#define HANDLOOP_SIM_INTERNAL_HTML_SNAPSHOTS_H_

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/harness_evaluation.h"
#include "sim/motion.h"
#include "sim/recording.h"
#include "sim/simulated_camera.h"

namespace handloop::sim::internal {

class FrameRecapturer {
 public:
  // Keeps references to scenario and rig.
  FrameRecapturer(const Scenario& scenario, const HandRig& rig, int threads);
  // The frame as RunScenario captured it: same camera, seed, frame index, time, scene.
  const CapturedFrame& Capture(int frame);

 private:
  const Scenario& scenario_;
  ScenarioScene scene_;
  SimulatedCamera camera_;
  CapturedFrame captured_;
};

// Up to `count` scored frames by largest tip error, largest first (ties: the earlier
// frame first), each at least `separation` frames from those chosen before it (so
// one error peak does not fill every snapshot; 1 = the plain worst frames).
std::vector<int> WorstFrames(const ScenarioMetrics& metrics, int count, int separation);

// The keypoints the evaluator scored `frame` with: its own pose, or the last pose the
// tracker returned before it; null if there is none.
const std::array<Eigen::Vector3d, kNumKeypoints>* ScoredEstimate(const ScenarioRun& run, int frame);

// Colour-mapped depth (sim/preview.h) with the ground-truth skeleton (green) and the
// estimate (red, if any) projected over it and `label` in the top-left corner;
// CV_8UC3 of the depth's size.
cv::Mat DrawSnapshot(const cv::Mat& depth_16u, const CameraIntrinsics& intrinsics,
                     const std::array<Eigen::Vector3d, kNumKeypoints>& truth,
                     const std::array<Eigen::Vector3d, kNumKeypoints>* estimate,
                     const std::string& label);

struct Snapshot {
  int frame = 0;
  double time_s = 0.0;
  double tip_error_mm = 0.0;
  std::string status;         // the tracker's
  bool pose_held = false;     // scored with an earlier frame's pose (this one had none)
  bool truth_matches = true;  // the re-simulated truth is the run's, bit for bit
  std::vector<std::uint8_t> png;
};

// The snapshots of `frames` (e.g. WorstFrames) of a result, re-simulated.
std::vector<Snapshot> MakeSnapshots(const Scenario& scenario, const HandRig& rig,
                                    const ScenarioResult& result, const std::vector<int>& frames,
                                    int threads);

// The same for a recorded sequence: its depth read back from disk; the truth drawn
// where annotated.
std::vector<Snapshot> MakeRecordedSnapshots(const Recording& recording,
                                            const ScenarioResult& result,
                                            const std::vector<int>& frames);

// Up to `count` tracked frames spread evenly over the run (first and last included):
// the snapshots of a run without annotations.
std::vector<int> SpreadFrames(const ScenarioRun& run, int count);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_HTML_SNAPSHOTS_H_

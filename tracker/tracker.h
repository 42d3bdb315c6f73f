// The tracker (paper sections 3-6): one depth frame in, one hand pose out. It sees
// nothing but the depth image, the camera intrinsics and the timestamp (and a decision
// forest trained offline): no ground truth at initialization, at recovery or anywhere
// else.
//
// Per frame: the depth as Gaussians (working volume, median, quadtree); with late
// fusion each quad labelled by the forest's majority vote (tracker/quad_labels.h);
// then either
//  - tracking: pose particles extrapolated from the two previous poses, each
//    optimized on equation 2: depth-only, or (late fusion, the last
//    guided_particles of them) the detection-guided energy of section 4.3. The
//    winner is the best depth-only energy at the particles' final poses; or
//  - initialization (first frame, and every frame while lost): an open hand on the
//    nearest blob in a few orientations (tracker/initialization.h), with late fusion
//    each also optimized on the detection-guided energy.
// Loss: no blob (no data), or the winner's energy below lost_energy for lost_frames
// frames in a row. With hand fitting on, the model is refit after the first frames.
#ifndef HANDLOOP_TRACKER_TRACKER_H_
#define HANDLOOP_TRACKER_TRACKER_H_

#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tracker/camera.h"
#include "tracker/decision_forest.h"
#include "tracker/hand_fitting.h"
#include "tracker/pose.h"
#include "tracker/tracker_config.h"

namespace handloop::tracker {

enum class TrackingStatus {
  kTracking,       // the pose follows from the previous frames
  kLost,           // no usable hand this frame; pose is the last one (or the zero pose)
  kReinitialized,  // the pose comes from initialization (the first frame, or recovery)
};
std::string_view TrackingStatusName(TrackingStatus status);

// Wall-clock milliseconds per stage (not deterministic).
struct TrackerTimings {
  double preprocess_ms = 0.0;      // median filter, quadtree, the energy's image
  double labelling_ms = 0.0;       // the forest's labels and the quads' votes (late fusion)
  double initialization_ms = 0.0;  // blob search and initial orientations
  double optimization_ms = 0.0;    // the particles
  double hand_fit_ms = 0.0;        // per-user fitting (one frame only)
  double total_ms = 0.0;
};

// Work done this frame: deterministic, the same on every run and thread count.
struct TrackerCounters {
  std::int64_t quads = 0;            // image Gaussians (quadtree leaves)
  std::int64_t labelled_pixels = 0;  // pixels the forest classified (late fusion)
  std::int64_t hand_quads = 0;       // quads whose majority label is a hand part
  std::int64_t gaussian_pairs = 0;   // Gaussian pairs whose overlap was evaluated
  std::int64_t evaluations = 0;      // energy evaluations
  std::int64_t iterations = 0;       // optimizer iterations (gradient evaluations)
  std::int64_t particles = 0;
  std::int64_t initialization_trials = 0;
};

struct TrackResult {
  TrackingStatus status = TrackingStatus::kLost;
  bool has_pose = false;  // false until the first successful initialization
  Pose pose = Pose::Zero();
  std::array<Eigen::Vector3d, kNumKeypoints> keypoints;  // DESIGN.md order, camera frame, mm
  double energy = 0.0;        // equation 2 at pose on this frame (0 without data)
  int winning_particle = -1;  // -1 unless status is tracking
  // The winning particle (or, when reinitialized, initialization trial) was optimized
  // on the detection-guided energy.
  bool guided_winner = false;
  // Late fusion, on a frame the particles ran: the best usable guided particle's final
  // pose (the pose when it won), whatever guided_own_track is; that track's next
  // start. Unset otherwise, and on the frame the hand fit replaces the pose.
  std::optional<Pose> guided_pose;
  HandScales hand_scales;  // of the model in use
  TrackerTimings timings;
  TrackerCounters counters;
};

// Reads and checks a forest model file (DecisionForest::Deserialize). Throws
// std::invalid_argument naming the file and the problem (unreadable, corrupt, ...).
std::shared_ptr<const DecisionForest> LoadDecisionForest(const std::string& path);

class Tracker {
 public:
  // Throws std::invalid_argument for intrinsics that are not finite and positive
  // (focal lengths, image size) or a config ValidateTrackerConfig refuses. Late fusion
  // (config.detection.mode, the default) needs a forest: `forest` when given (shared,
  // e.g. by the trackers of a suite), else the file config.detection.forest_path;
  // without either, or for a file that does not load, std::invalid_argument naming
  // the problem. Depth-only ignores both.
  explicit Tracker(const CameraIntrinsics& intrinsics, const TrackerConfig& config = {},
                   std::shared_ptr<const DecisionForest> forest = nullptr);
  ~Tracker();
  Tracker(Tracker&&) noexcept;
  Tracker& operator=(Tracker&&) noexcept;

  // depth: CV_16UC1 of the intrinsics' size, mm, 0 (or any value outside the working
  // volume, e.g. the DepthSense codes) = no data. timestamp: seconds, finite; only
  // recorded (the particles extrapolate per frame). Throws std::invalid_argument
  // naming the problem for an empty image, another type, or a timestamp that is not
  // finite. Neither a frame without a hand (all zero) nor one of another size (a
  // sensor fault) is an error: status lost, the last pose held, and the next usable
  // frame re-initializes from depth. The pose is always finite.
  TrackResult Track(const cv::Mat& depth, double timestamp_s);

  // Forgets the motion: the next frame initializes. Keeps a fitted hand model.
  void Reset();

  const HandModel& model() const;
  const TrackerConfig& config() const;
  std::int64_t frames() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_TRACKER_H_

// The Tracker on simulated depth: initialization and recovery from depth alone,
// tracking a motion, loss, determinism across thread counts, and bad input. The
// simulator's ground truth only scores the results here; the tracker never sees it.
#include "tracker/tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "tests/tracker/simulated_frames.h"

namespace handloop::tracker {
namespace {

TEST(TrackerTest, InitializesFromDepthAlone) {
  const std::vector<std::pair<std::string, double>> cases = {
      {"open", 0.0}, {"relaxed", 0.6}, {"open", -0.8}, {"count_3", 0.3}, {"tiger_grasp", -0.4}};
  for (const auto& [name, roll] : cases) {
    const FrameSequence sequence =
        Interpolated(NamedPoseScene(name, 30, 380, roll), NamedPoseScene(name, 30, 380, roll), 1);
    Tracker tracker(CameraIntrinsics(), DepthOnlyConfig());
    const TrackResult result = tracker.Track(sequence.depth[0], 0.0);
    const double error = MeanFingertipError(result.keypoints, sequence.truth[0]);
    std::cout << name << " roll " << roll << ": " << TrackingStatusName(result.status)
              << ", energy " << result.energy << ", fingertip error " << error << " mm, "
              << result.counters.initialization_trials << " trials, "
              << result.timings.initialization_ms << " ms\n";
    EXPECT_EQ(result.status, TrackingStatus::kReinitialized) << name;
    EXPECT_TRUE(result.has_pose);
    EXPECT_LT(error, 15.0) << name << " roll " << roll;
  }
}

// A frame of another size mid-sequence (a sensor fault) is lost with the pose held,
// never an exception, and the next frame of the right size re-initializes from depth.
TEST(TrackerTest, FrameOfAnotherSizeIsLostAndRecovers) {
  const sim::SceneState scene = NamedPoseScene("open", 30, 380, 0.0);
  const FrameSequence sequence = Interpolated(scene, scene, 3);
  Tracker tracker(CameraIntrinsics(), DepthOnlyConfig());
  const TrackResult first = tracker.Track(sequence.depth[0], 0.0);
  ASSERT_TRUE(first.has_pose);
  for (const cv::Size size : {cv::Size(160, 120), cv::Size(640, 480), cv::Size(320, 1)}) {
    const TrackResult wrong = tracker.Track(cv::Mat::zeros(size, CV_16UC1), 1.0 / 60);
    EXPECT_EQ(wrong.status, TrackingStatus::kLost) << size;
    EXPECT_TRUE(wrong.has_pose);
    for (int dof = 0; dof < kNumDofs; ++dof) EXPECT_EQ(wrong.pose[dof], first.pose[dof]);
    for (const auto& k : wrong.keypoints) EXPECT_TRUE(k.allFinite());
  }
  const TrackResult again = tracker.Track(sequence.depth[1], 2.0 / 60);
  EXPECT_EQ(again.status, TrackingStatus::kReinitialized);
  EXPECT_LT(MeanFingertipError(again.keypoints, sequence.truth[1]), 15.0);
}

TEST(TrackerTest, TracksAMotion) {
  sim::SceneState from = NamedPoseScene("open", 40, 420, 0.1);
  sim::SceneState to = NamedPoseScene("tiger_grasp", -10, 360, -0.3);
  const FrameSequence sequence = Interpolated(from, to, 40);
  Tracker tracker(CameraIntrinsics(), DepthOnlyConfig());
  double worst = 0.0, sum = 0.0;
  for (size_t i = 0; i < sequence.depth.size(); ++i) {
    const TrackResult result = tracker.Track(sequence.depth[i], i / 60.0);
    const double error = MeanFingertipError(result.keypoints, sequence.truth[i]);
    worst = std::max(worst, error);
    sum += error;
    EXPECT_EQ(result.status, i == 0 ? TrackingStatus::kReinitialized : TrackingStatus::kTracking)
        << "frame " << i;
  }
  std::cout << "mean fingertip error " << sum / sequence.depth.size() << " mm, worst " << worst
            << " mm\n";
  EXPECT_LT(sum / sequence.depth.size(), 12.0);
}

// Closing to a fist in 1 s and opening again: the paper's depth-only energy drifts to
// 20 mm at the fist (curled fingers slide onto data the palm explains); the anatomical
// settings stay near 11 mm at worst (tracker/README.md, "Convergence"). At twice the
// speed neither holds the fist (23 and 19 mm), and the anatomical one is slower to
// open again.
TEST(TrackerTest, AnatomicalEnergyTracksAFistClosingAndOpening) {
  const FrameSequence closing =
      Interpolated(NamedPoseScene("open", 30, 400, 0.1), NamedPoseScene("fist", 30, 400, 0.1), 60);
  const FrameSequence opening = Interpolated(NamedPoseScene("fist", 30, 400, 0.1),
                                             NamedPoseScene("open", 30, 400, 0.1), 60, 6);
  double mean_error[2] = {0.0, 0.0};
  for (const bool anatomical : {false, true}) {
    TrackerConfig config = DepthOnlyConfig();
    if (anatomical) {
      config.weights = AnatomicalEnergy().weights;
      config.energy_options = AnatomicalEnergy().options;
    }
    Tracker tracker(CameraIntrinsics(), config);
    double sum = 0.0, worst = 0.0;
    int frames = 0;
    for (const FrameSequence* part : {&closing, &opening}) {
      for (size_t i = 0; i < part->depth.size(); ++i, ++frames) {
        const TrackResult result = tracker.Track(part->depth[i], frames / 60.0);
        const double error = MeanFingertipError(result.keypoints, part->truth[i]);
        sum += error;
        worst = std::max(worst, error);
      }
    }
    mean_error[anatomical] = sum / frames;
    std::cout << (anatomical ? "anatomical" : "paper") << " energy: mean fingertip error "
              << mean_error[anatomical] << " mm, worst " << worst << " mm\n";
  }
  EXPECT_LT(mean_error[1], mean_error[0]);
  EXPECT_LT(mean_error[1], 10.0);
}

TEST(TrackerTest, LosesTheHandWithoutDataAndRecoversWhenItReturns) {
  const FrameSequence sequence = Interpolated(NamedPoseScene("open", 20, 400, 0.2),
                                              NamedPoseScene("relaxed", 30, 390, 0.25), 12);
  const cv::Mat empty_view = cv::Mat::zeros(240, 320, CV_16UC1);
  Tracker tracker(CameraIntrinsics(), DepthOnlyConfig());
  std::vector<TrackingStatus> statuses;
  for (int i = 0; i < 12; ++i) {
    // Frames 4-7: the hand is gone (nothing in the working volume).
    const bool gone = i >= 4 && i < 8;
    const TrackResult result = tracker.Track(gone ? empty_view : sequence.depth[i], i / 60.0);
    statuses.push_back(result.status);
    EXPECT_TRUE(result.pose.allFinite());
    if (!gone) {
      EXPECT_LT(MeanFingertipError(result.keypoints, sequence.truth[i]), 10.0) << "frame " << i;
    }
  }
  using S = TrackingStatus;
  const std::vector<TrackingStatus> expected = {
      S::kReinitialized, S::kTracking, S::kTracking,      S::kTracking, S::kLost,     S::kLost,
      S::kLost,          S::kLost,     S::kReinitialized, S::kTracking, S::kTracking, S::kTracking};
  EXPECT_EQ(statuses, expected);
}

TEST(TrackerTest, LowEnergyForLostFramesInARowMeansLost) {
  // A flat board where the hand was: data, but no hand in it.
  const FrameSequence sequence =
      Interpolated(NamedPoseScene("open", 20, 400), NamedPoseScene("open", 20, 400), 1);
  cv::Mat board = cv::Mat::zeros(240, 320, CV_16UC1);
  board(cv::Rect(100, 60, 120, 120)).setTo(420);
  TrackerConfig config = DepthOnlyConfig();
  config.initialization.lost_frames = 3;
  Tracker tracker(CameraIntrinsics(), config);
  EXPECT_EQ(tracker.Track(sequence.depth[0], 0.0).status, TrackingStatus::kReinitialized);
  std::vector<TrackingStatus> statuses;
  for (int i = 1; i <= 5; ++i) {
    const TrackResult result = tracker.Track(board, i / 60.0);
    EXPECT_LT(result.energy, config.initialization.lost_energy);
    statuses.push_back(result.status);
  }
  using S = TrackingStatus;
  EXPECT_EQ(statuses, (std::vector<TrackingStatus>{S::kTracking, S::kTracking, S::kLost, S::kLost,
                                                   S::kLost}));
}

TEST(TrackerTest, IdenticalWithOneAndTwoThreads) {
  const FrameSequence sequence = Interpolated(NamedPoseScene("open", 40, 420, 0.1),
                                              NamedPoseScene("count_3", 0, 380, -0.2), 10);
  std::vector<TrackResult> results[2];
  for (int threads : {1, 2}) {
    TrackerConfig config = DepthOnlyConfig();
    config.threads = threads;
    config.particles.count = 3;
    Tracker tracker(CameraIntrinsics(), config);
    for (size_t i = 0; i < sequence.depth.size(); ++i) {
      results[threads - 1].push_back(tracker.Track(sequence.depth[i], i / 60.0));
    }
  }
  ExpectSameResults(results[0], results[1]);
  // Three particles did differ: not every frame's winner is particle 0.
  int other_winners = 0;
  for (const TrackResult& r : results[0]) other_winners += r.winning_particle > 0;
  EXPECT_GT(other_winners, 0);
}

TEST(TrackerTest, RefusesBadFramesAndIntrinsics) {
  Tracker tracker(CameraIntrinsics(), DepthOnlyConfig());
  const auto refuses = [&](const cv::Mat& depth, double timestamp, const std::string& words) {
    try {
      tracker.Track(depth, timestamp);
      ADD_FAILURE() << "accepted: " << words;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(words), std::string::npos) << error.what();
    }
  };
  refuses(cv::Mat(), 0.0, "empty");
  refuses(cv::Mat::zeros(240, 320, CV_32FC1), 0.0, "CV_16UC1");
  refuses(cv::Mat::zeros(240, 320, CV_16UC3), 0.0, "CV_16UC1");
  refuses(cv::Mat::zeros(240, 320, CV_16UC1), std::nan(""), "timestamp");

  // An all-zero frame and one of DepthSense codes only are no hand: lost, finite.
  for (const std::uint16_t value : {std::uint16_t{0}, std::uint16_t{32001}}) {
    const TrackResult result = tracker.Track(cv::Mat(240, 320, CV_16UC1, cv::Scalar(value)), 1.0);
    EXPECT_EQ(result.status, TrackingStatus::kLost);
    EXPECT_FALSE(result.has_pose);
    EXPECT_TRUE(result.pose.allFinite());
    for (const auto& k : result.keypoints) EXPECT_TRUE(k.allFinite());
  }

  for (const double focal : {0.0, -200.0, std::nan(""), HUGE_VAL}) {
    CameraIntrinsics intrinsics;
    intrinsics.fy = focal;
    EXPECT_THROW(Tracker{intrinsics}, std::invalid_argument) << focal;
  }
  CameraIntrinsics no_size;
  no_size.width = 0;
  EXPECT_THROW(Tracker{no_size}, std::invalid_argument);
}

}  // namespace
}  // namespace handloop::tracker

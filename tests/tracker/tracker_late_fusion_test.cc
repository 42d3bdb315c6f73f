// The Tracker's late fusion (paper section 5) on simulated depth: the forest labels
// the quads, the last particle runs on the detection-guided energy and the winner is
// chosen by the depth-only energy; bitwise the same with 1 and 2 threads; a forest is
// required and checked.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <vector>

#include "tests/tracker/simulated_frames.h"
#include "tests/tracker/small_forest.h"
#include "tracker/tracker.h"

namespace handloop::tracker {
namespace {

using ::testing::HasSubstr;

const FrameSequence& Motion() {
  static const FrameSequence sequence = Interpolated(NamedPoseScene("open", 40, 420, 0.1),
                                                     NamedPoseScene("count_3", 0, 380, -0.4), 24);
  return sequence;
}

TrackerConfig LateFusion(int particles, int threads) {
  TrackerConfig config;  // late fusion is the default
  config.particles.count = particles;
  config.threads = threads;
  return config;
}

TEST(TrackerLateFusionTest, LabelsTheQuadsAndRunsTheLastParticleOnTheGuidedEnergy) {
  Tracker tracker(CameraIntrinsics(), LateFusion(2, 1), SmallTestForest());
  int guided_wins = 0;
  double error_sum = 0.0;
  for (size_t i = 0; i < Motion().depth.size(); ++i) {
    const TrackResult result = tracker.Track(Motion().depth[i], i / 60.0);
    ASSERT_NE(result.status, TrackingStatus::kLost) << i;
    // Every pixel the quadtree used was classified, and most quads are hand parts.
    EXPECT_GT(result.counters.labelled_pixels, 1000) << i;
    EXPECT_GT(result.counters.hand_quads, result.counters.quads / 2) << i;
    if (i > 0) {
      EXPECT_EQ(result.counters.particles, 2);
      // Particle 1, the last, is the guided one.
      EXPECT_EQ(result.guided_winner, result.winning_particle == 1) << i;
    }
    guided_wins += result.guided_winner;
    error_sum += MeanFingertipError(result.keypoints, Motion().truth[i]);
  }
  const double mean_error = error_sum / Motion().depth.size();
  std::cout << "late fusion: guided particle won " << guided_wins << " of " << Motion().depth.size()
            << " frames, tip error mean " << mean_error << " mm\n";
  EXPECT_LT(mean_error, 20.0);
}

TEST(TrackerLateFusionTest, IdenticalWithOneAndTwoThreads) {
  std::vector<TrackResult> results[2];
  for (int threads : {1, 2}) {
    Tracker tracker(CameraIntrinsics(), LateFusion(3, threads), SmallTestForest());
    for (size_t i = 0; i < 12; ++i) {
      results[threads - 1].push_back(tracker.Track(Motion().depth[i], i / 60.0));
    }
  }
  ExpectSameResults(results[0], results[1]);
}

TEST(TrackerLateFusionTest, DepthOnlyNeitherNeedsNorUsesAForest) {
  Tracker with(CameraIntrinsics(), DepthOnlyConfig(), SmallTestForest());
  Tracker without(CameraIntrinsics(), DepthOnlyConfig());
  for (size_t i = 0; i < 4; ++i) {
    const TrackResult a = with.Track(Motion().depth[i], i / 60.0);
    const TrackResult b = without.Track(Motion().depth[i], i / 60.0);
    EXPECT_EQ(a.pose, b.pose);
    EXPECT_EQ(a.counters.labelled_pixels, 0);
    EXPECT_FALSE(a.guided_winner);
  }
}

std::string MessageOf(const TrackerConfig& config) {
  try {
    Tracker tracker(CameraIntrinsics(), config);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "(accepted)";
}

TEST(TrackerLateFusionTest, NeedsAForestThatLoads) {
  TrackerConfig config;
  EXPECT_THAT(MessageOf(config), HasSubstr("late_fusion needs a decision forest"));
  config.detection.forest_path = "/nonexistent/dir/model.forest";
  EXPECT_THAT(MessageOf(config), HasSubstr("/nonexistent/dir/model.forest: cannot be read"));

  const std::string path = ::testing::TempDir() + "late_fusion_test.forest";
  std::string bytes = SmallTestForest()->Serialize();
  { std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() / 2); }
  config.detection.forest_path = path;
  EXPECT_THAT(MessageOf(config), HasSubstr(path + ": "));
  { std::ofstream(path, std::ios::binary) << bytes; }
  EXPECT_EQ(MessageOf(config), "(accepted)");
  EXPECT_EQ(LoadDecisionForest(path)->Serialize(), bytes);

  // More guided particles than particles; as many is the guided energy alone.
  config.particles.count = 1;
  config.detection.guided_particles = 2;
  EXPECT_THAT(MessageOf(config), HasSubstr("guided_particles (2) must be at most particles (1)"));
  config.detection.guided_particles = 1;
  EXPECT_EQ(MessageOf(config), "(accepted)");
  std::remove(path.c_str());
}

// Every particle guided (the ablation of the guided energy alone): the guided particle
// wins every tracked frame, and the labels steer the pose (it differs from depth-only).
TEST(TrackerLateFusionTest, AllParticlesGuidedIsTheGuidedEnergyAlone) {
  TrackerConfig all_guided = LateFusion(1, 1);
  all_guided.detection.guided_particles = 1;
  Tracker guided(CameraIntrinsics(), all_guided, SmallTestForest());
  TrackerConfig depth_config = LateFusion(1, 1);
  depth_config.detection.mode = TrackerMode::kDepthOnly;
  Tracker depth_only(CameraIntrinsics(), depth_config, nullptr);
  int differ = 0;
  for (size_t i = 0; i < Motion().depth.size(); ++i) {
    const TrackResult a = guided.Track(Motion().depth[i], i / 60.0);
    const TrackResult b = depth_only.Track(Motion().depth[i], i / 60.0);
    if (i > 0 && a.status == TrackingStatus::kTracking) {
      EXPECT_TRUE(a.guided_winner) << i;
    }
    differ += a.keypoints != b.keypoints ? 1 : 0;
  }
  EXPECT_GT(differ, 0);
}

// A guided particle with a head start, so that it wins most frames whatever the build's
// rounding: no particle iterates on its own energy, and only the guided one is then
// refined on the depth-only energy (the depth-only ones keep their extrapolated starts).
TrackerConfig GuidedHeadStart(int particles) {
  TrackerConfig config = LateFusion(particles, 1);
  config.particles.alpha_sigma = 0.0;  // every particle extrapolates alike
  config.optimizer.iterations = 0;
  config.detection.guided_refine_iterations = 10;
  config.detection.guided_win_margin = 0.0;
  return config;
}

// With a margin no depth-only energy reaches (1), late fusion is its depth-only
// particles' tracker, frame for frame. A guided particle that beats them wins without
// a margin, and not with one it does not beat.
TEST(TrackerLateFusionTest, AGuidedParticleWinsOnlyByMoreThanTheMargin) {
  TrackerConfig depth_config = LateFusion(2, 1);
  depth_config.detection.mode = TrackerMode::kDepthOnly;
  Tracker depth_only(CameraIntrinsics(), depth_config);
  TrackerConfig config = LateFusion(3, 1);
  config.detection.guided_win_margin = 1.0;
  Tracker never(CameraIntrinsics(), config, SmallTestForest());
  for (size_t i = 0; i < Motion().depth.size(); ++i) {
    const TrackResult expected = depth_only.Track(Motion().depth[i], i / 60.0);
    const TrackResult result = never.Track(Motion().depth[i], i / 60.0);
    EXPECT_FALSE(result.guided_winner) << i;
    EXPECT_EQ(result.pose, expected.pose) << i;
    EXPECT_EQ(result.energy, expected.energy) << i;
  }
  config = GuidedHeadStart(3);
  Tracker any(CameraIntrinsics(), config, SmallTestForest());
  config.detection.guided_win_margin = 1.0;
  Tracker blocked(CameraIntrinsics(), config, SmallTestForest());
  int guided_wins = 0, blocked_wins = 0;
  for (size_t i = 0; i < Motion().depth.size(); ++i) {
    guided_wins += any.Track(Motion().depth[i], i / 60.0).guided_winner ? 1 : 0;
    blocked_wins += blocked.Track(Motion().depth[i], i / 60.0).guided_winner ? 1 : 0;
  }
  EXPECT_GT(guided_wins, static_cast<int>(Motion().depth.size()) / 2);
  EXPECT_EQ(blocked_wins, 0);
}

std::vector<TrackResult> TrackAll(const TrackerConfig& config, const FrameSequence& motion) {
  Tracker tracker(CameraIntrinsics(), config, SmallTestForest());
  std::vector<TrackResult> results;
  for (size_t i = 0; i < motion.depth.size(); ++i) {
    results.push_back(tracker.Track(motion.depth[i], i / 60.0));
  }
  return results;
}

// Fingers opening from a fist and a quick claw, besides Motion(): with every particle
// extrapolated alike and no margin the guided particle wins some of their frames.
const FrameSequence& OpeningMotion() {
  static const FrameSequence sequence = Interpolated(NamedPoseScene("fist", 40, 420, 0.1),
                                                     NamedPoseScene("count_3", 0, 380, -0.4), 16);
  return sequence;
}
const FrameSequence& ClawMotion() {
  static const FrameSequence sequence = Interpolated(
      NamedPoseScene("count_3", 40, 420, 0.1), NamedPoseScene("tiger_grasp", 0, 380, -0.4), 10);
  return sequence;
}

// With guided_own_track the guided particle follows its own poses, whoever wins: frame
// for frame they are those of the guided energy alone (whose particle is its own
// winner), also after a frame it won. Without, it restarts from the winner and they
// part.
TEST(TrackerLateFusionTest, AnOwnTrackKeepsTheGuidedParticlesPoses) {
  TrackerConfig config = LateFusion(3, 1);
  config.particles.alpha_sigma = 0.0;  // every particle extrapolates alike
  config.detection.guided_win_margin = 0.0;
  TrackerConfig alone_config = config;
  alone_config.particles.count = 1;
  alone_config.detection.guided_particles = 1;
  int frames = 0, differ = 0, wins_after_a_loss = 0;
  for (const FrameSequence* motion : {&Motion(), &OpeningMotion(), &ClawMotion()}) {
    const std::vector<TrackResult> alone = TrackAll(alone_config, *motion);
    config.detection.guided_own_track = true;
    const std::vector<TrackResult> own = TrackAll(config, *motion);
    config.detection.guided_own_track = false;
    const std::vector<TrackResult> winners = TrackAll(config, *motion);
    for (size_t i = 1; i < motion->depth.size(); ++i) {
      ASSERT_EQ(own[i].status, TrackingStatus::kTracking) << i;
      ASSERT_TRUE(own[i].guided_pose.has_value() && winners[i].guided_pose.has_value()) << i;
      EXPECT_EQ(*own[i].guided_pose, alone[i].pose) << i;
      if (own[i].guided_winner) {
        EXPECT_EQ(*own[i].guided_pose, own[i].pose) << i;
        wins_after_a_loss += own[i - 1].guided_winner ? 0 : 1;
      }
      differ += *winners[i].guided_pose != alone[i].pose ? 1 : 0;
      ++frames;
    }
  }
  EXPECT_GT(wins_after_a_loss, 0);
  EXPECT_GT(differ, frames / 2);
}

// The hand fit replaces the frame's pose with one of the fitted model, so the guided
// particle's pose of that frame (of the model before) is not reported.
TEST(TrackerLateFusionTest, TheHandFitFrameReportsNoGuidedPose) {
  TrackerConfig config = LateFusion(3, 1);
  config.hand_fit.enabled = true;
  Tracker tracker(CameraIntrinsics(), config, SmallTestForest());
  int fit_frames = 0, guided_poses = 0;
  for (size_t i = 0; i < Motion().depth.size(); ++i) {
    const TrackResult result = tracker.Track(Motion().depth[i], i / 60.0);
    if (result.timings.hand_fit_ms > 0.0) {
      ++fit_frames;
      EXPECT_FALSE(result.guided_pose.has_value()) << i;
    } else if (result.status == TrackingStatus::kTracking) {
      EXPECT_TRUE(result.guided_pose.has_value()) << i;
      guided_poses += result.guided_pose.has_value() ? 1 : 0;
    }
  }
  EXPECT_EQ(fit_frames, 1);
  EXPECT_GT(guided_poses, 10);
}

}  // namespace
}  // namespace handloop::tracker

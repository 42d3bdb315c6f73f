// Fault injection (sim/faults.h): each kind changes only its frames, as documented,
// and the same seed gives the same faults.
#include "sim/faults.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <tuple>
#include <vector>

namespace handloop::sim {
namespace {

SensorFrame Frame(std::uint16_t depth = 500) {
  SensorFrame frame;
  frame.depth = cv::Mat(240, 320, CV_16UC1, cv::Scalar(depth));
  frame.amplitude = cv::Mat(240, 320, CV_32FC1, cv::Scalar(1.0f));
  frame.status = cv::Mat(240, 320, CV_8UC1, cv::Scalar(kPixelValid));
  return frame;
}

Fault Make(FaultKind kind, int first, int last) {
  Fault fault;
  fault.kind = kind;
  fault.first_frame = first;
  fault.last_frame = last;
  return fault;
}

double InvalidFraction(const SensorFrame& frame) {
  return 1.0 - cv::countNonZero(frame.depth) / static_cast<double>(frame.depth.total());
}

TEST(FaultsTest, EachKindActsOnlyOnItsFrames) {
  const std::vector<Fault> faults = {Make(FaultKind::kZeroFrame, 3, 3)};
  for (int frame = 0; frame < 6; ++frame) {
    SensorFrame sensor = Frame();
    ApplySensorFaults(faults, 1, frame, &sensor);
    EXPECT_TRUE(sensor.delivered);
    EXPECT_EQ(cv::countNonZero(sensor.depth), frame == 3 ? 0 : 320 * 240) << frame;
    if (frame == 3) {
      EXPECT_EQ(cv::countNonZero(sensor.status != kPixelBurst), 0);
    }
  }
}

TEST(FaultsTest, DropDeliversNothingWithItsProbability) {
  Fault always = Make(FaultKind::kDrop, 0, 9);
  SensorFrame sensor = Frame();
  ApplySensorFaults({always}, 1, 5, &sensor);
  EXPECT_FALSE(sensor.delivered);
  EXPECT_TRUE(sensor.depth.empty());

  Fault sometimes = Make(FaultKind::kDrop, 0, 9999);
  sometimes.probability = 0.3;
  int dropped = 0;
  for (int frame = 0; frame < 10000; ++frame) {
    SensorFrame f;
    f.depth = cv::Mat(2, 2, CV_16UC1, cv::Scalar(1));
    ApplySensorFaults({sometimes}, 7, frame, &f);
    dropped += !f.delivered;
  }
  EXPECT_NEAR(dropped / 10000.0, 0.3, 0.02);
}

TEST(FaultsTest, InvalidPixelsComeInBlocksNearTheFractionAndAreSeeded) {
  Fault fault = Make(FaultKind::kInvalidPixels, 0, 100);
  fault.fraction = 0.3;
  fault.block_px = 8;
  SensorFrame a = Frame(), b = Frame(), c = Frame(), d = Frame();
  ApplySensorFaults({fault}, 11, 4, &a);
  ApplySensorFaults({fault}, 11, 4, &b);
  ApplySensorFaults({fault}, 11, 5, &c);
  ApplySensorFaults({fault}, 12, 4, &d);
  EXPECT_NEAR(InvalidFraction(a), 0.3, 0.05);
  EXPECT_EQ(cv::countNonZero(a.depth != b.depth), 0);  // same seed and frame: same
  EXPECT_GT(cv::countNonZero(a.depth != c.depth), 0);  // drawn anew each frame
  EXPECT_GT(cv::countNonZero(a.depth != d.depth), 0);  // and per seed
  // Whole 8 x 8 blocks: within a block every pixel agrees.
  for (int y = 0; y < 240; y += 8) {
    for (int x = 0; x < 320; x += 8) {
      const int valid = cv::countNonZero(a.depth(cv::Rect(x, y, 8, 8)));
      EXPECT_TRUE(valid == 0 || valid == 64) << x << " " << y;
    }
  }
  // Blocks that overhang the image are clipped, never out of bounds.
  fault.block_px = 7;
  SensorFrame e = Frame();
  ApplySensorFaults({fault}, 11, 4, &e);
  EXPECT_NEAR(InvalidFraction(e), 0.3, 0.05);
}

TEST(FaultsTest, WrongSizeResizesEveryImage) {
  Fault fault = Make(FaultKind::kWrongSize, 2, 2);
  fault.width = 640;
  fault.height = 480;
  SensorFrame sensor = Frame();
  ApplySensorFaults({fault}, 1, 2, &sensor);
  EXPECT_EQ(sensor.depth.size(), cv::Size(640, 480));
  EXPECT_EQ(sensor.amplitude.size(), cv::Size(640, 480));
  EXPECT_EQ(sensor.status.size(), cv::Size(640, 480));
  EXPECT_EQ(sensor.depth.type(), CV_16UC1);
  EXPECT_EQ(cv::countNonZero(sensor.depth != 500), 0);
}

TEST(FaultsTest, TeleportsDisplaceTheHandFromTheirFrameAndAddUp) {
  Fault away = Make(FaultKind::kTeleport, 10, 10);
  away.offset_mm = {90, 0, 5};
  Fault back = Make(FaultKind::kTeleport, 20, 20);
  back.offset_mm = {-90, 0, 0};
  for (const auto& [frame, x, z] : std::vector<std::tuple<int, double, double>>{
           {9, 0, 400}, {10, 90, 405}, {19, 90, 405}, {20, 0, 405}}) {
    SceneState scene;
    scene.hand_pose.dofs[2] = 400;
    ApplySceneFaults({away, back}, frame, &scene);
    EXPECT_EQ(scene.hand_pose.dofs[0], x) << frame;
    EXPECT_EQ(scene.hand_pose.dofs[2], z) << frame;
  }
  // Teleports are recovered from the jump on; sensor faults from after their range.
  EXPECT_EQ(away.RecoveryStart(), 10);
  EXPECT_EQ(Make(FaultKind::kZeroFrame, 3, 5).RecoveryStart(), 6);
}

TEST(FaultsTest, DroppedFramesStayDroppedAndLaterFaultsSkipThem) {
  const std::vector<Fault> faults = {Make(FaultKind::kDrop, 0, 0),
                                     Make(FaultKind::kZeroFrame, 0, 0)};
  SensorFrame sensor = Frame();
  ApplySensorFaults(faults, 1, 0, &sensor);
  EXPECT_FALSE(sensor.delivered);
  SensorFrame sensor_dropped;
  sensor_dropped.delivered = false;
  ApplySensorFaults({Make(FaultKind::kWrongSize, 0, 0)}, 1, 0, &sensor_dropped);
  EXPECT_TRUE(sensor_dropped.depth.empty());
}

}  // namespace
}  // namespace handloop::sim

#include "sim/hand_frame_renderer.h"

#include <gtest/gtest.h>

#include <set>

#include "sim/mesh_generator.h"
#include "sim/rig_io.h"
#include "sim/skinning.h"
#include "tests/sim/test_hands.h"

namespace handloop::sim {
namespace {

using testing::DefaultRig;

SceneState FrontalScene(const std::string& pose_name) {
  SceneState scene;
  scene.hand_pose = *FindNamedPose(pose_name);
  scene.hand_pose.dofs[2] = 400.0;
  scene.hand_pose.dofs[1] = 40.0;  // wrist below centre so the fingers fit
  return scene;
}

bool BitwiseEqual(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         std::equal(a.datastart, a.dataend, b.datastart);
}

RenderOutputs AllOutputs() {
  RenderOutputs outputs;
  outputs.object_ids = true;
  outputs.normals = true;
  return outputs;
}

TEST(HandFrameRenderer, FrontalOpenHandShowsEveryPartLabel) {
  HandFrameRenderer renderer(DefaultRig(), CameraIntrinsics());
  RenderedFrame frame;
  renderer.Render(FrontalScene("open"), AllOutputs(), &frame);
  std::set<int> labels;
  for (int v = 0; v < frame.labels.rows; ++v) {
    for (int u = 0; u < frame.labels.cols; ++u) labels.insert(frame.labels.at<std::uint8_t>(v, u));
  }
  EXPECT_EQ(labels.size(), static_cast<size_t>(kNumPartLabels + 1));  // with 0 = not hand
}

TEST(HandFrameRenderer, NamedPosesDoWhatTheirNamesSay) {
  const auto tips = [](const std::string& name) {
    return Keypoints(PoseSkeleton(DefaultRig(), *FindNamedPose(name)));
  };
  const double hand_length = HandLength(DefaultRig().mesh);
  // Pinch: the thumb and index fingertips touch.
  const auto pinch = tips("pinch");
  EXPECT_LT((pinch[4] - pinch[8]).norm(), 15.0);
  // Fist: every fingertip is curled back to within half a hand length of the wrist.
  const auto fist = tips("fist");
  for (int tip : {8, 12, 16, 20}) EXPECT_LT((fist[tip] - fist[0]).norm(), 0.5 * hand_length) << tip;
  // Point and count_1: the index is out, the others are curled.
  for (const char* name : {"point", "count_1"}) {
    const auto pose = tips(name);
    EXPECT_GT((pose[8] - pose[0]).norm(), 0.9 * hand_length) << name;
    EXPECT_LT((pose[12] - pose[0]).norm(), 0.5 * hand_length) << name;
  }
  // v_sign: index and middle out and apart, ring and pinky curled.
  const auto v_sign = tips("v_sign");
  EXPECT_GT((v_sign[8] - v_sign[12]).norm(), 40.0);
  EXPECT_LT((v_sign[16] - v_sign[0]).norm(), 0.5 * hand_length);
  // count_n extends n fingers.
  for (int count = 1; count <= 4; ++count) {
    const auto pose = tips("count_" + std::to_string(count));
    for (int finger = 1; finger <= 4; ++finger) {
      const double reach = (pose[4 * finger + 4] - pose[0]).norm();
      if (finger <= count) {
        EXPECT_GT(reach, 0.85 * hand_length) << count << " " << finger;
      } else {
        EXPECT_LT(reach, 0.5 * hand_length) << count << " " << finger;
      }
    }
  }
}

TEST(HandFrameRenderer, KeypointsProjectOntoTheRenderedHand) {
  HandFrameRenderer renderer(DefaultRig(), CameraIntrinsics());
  RenderedFrame frame;
  const FrameGroundTruth truth = renderer.Render(FrontalScene("open"), AllOutputs(), &frame);
  for (int finger = 0; finger < kNumFingers; ++finger) {
    const int keypoint = 4 * (finger + 1);  // fingertips sit on the surface
    const Eigen::Vector2d pixel = truth.keypoints_pixels[keypoint];
    const cv::Point nearest(static_cast<int>(std::lround(pixel.x())),
                            static_cast<int>(std::lround(pixel.y())));
    // The tip joint is the end of the fingertip: the nearest hand pixel lies within 2 px.
    bool found = false;
    for (int dv = -2; dv <= 2 && !found; ++dv) {
      for (int du = -2; du <= 2 && !found; ++du) {
        const float depth = frame.depth_mm.at<float>(nearest.y + dv, nearest.x + du);
        found = frame.object_ids.at<std::uint8_t>(nearest.y + dv, nearest.x + du) == kObjectHand &&
                std::abs(depth - truth.keypoints_camera[keypoint].z()) < 15.0;
      }
    }
    EXPECT_TRUE(found) << "fingertip " << finger;
  }
}

TEST(HandFrameRenderer, MovingTheCameraEqualsMovingTheHandTheOtherWay) {
  HandFrameRenderer renderer(DefaultRig(), CameraIntrinsics());
  SceneState moved_hand = FrontalScene("pinch");
  moved_hand.hand_pose.dofs[0] -= 30.0;
  SceneState moved_camera = FrontalScene("pinch");
  moved_camera.camera_from_world.translation() = Eigen::Vector3d(-30.0, 0, 0);
  RenderedFrame a, b;
  renderer.Render(moved_hand, AllOutputs(), &a);
  renderer.Render(moved_camera, AllOutputs(), &b);
  EXPECT_TRUE(BitwiseEqual(a.labels, b.labels));
  EXPECT_LT(cv::norm(a.depth_mm, b.depth_mm, cv::NORM_INF), 1e-3);
}

TEST(HandFrameRenderer, MetreAndMillimetreFilesRenderTheSameHand) {
  const std::string dir = testing::FreshTempDir("frame_units");
  const HandMesh mesh = GenerateHandMesh(HandShape(), Side::kRight);
  RigSaveOptions millimetres;
  millimetres.millimetres_per_unit = 1.0;
  SaveHandMesh(mesh, Side::kRight, dir + "/hand_m.glb");
  SaveHandMesh(mesh, Side::kRight, dir + "/hand_mm.glb", millimetres);
  const HandRig from_m = LoadHandRig(dir + "/hand_m.glb");
  const HandRig from_mm = LoadHandRig(dir + "/hand_mm.glb");
  RenderedFrame a, b;
  HandFrameRenderer(from_m, CameraIntrinsics()).Render(FrontalScene("v_sign"), AllOutputs(), &a);
  HandFrameRenderer(from_mm, CameraIntrinsics()).Render(FrontalScene("v_sign"), AllOutputs(), &b);
  EXPECT_GT(cv::countNonZero(a.labels), 3000);
  // Float rounding of the unit conversion moves vertices by far less than 0.01 mm.
  EXPECT_LT(cv::norm(a.depth_mm, b.depth_mm, cv::NORM_INF), 0.01);
  EXPECT_LT(cv::countNonZero(a.labels != b.labels), 5);
}

TEST(HandFrameRenderer, DeterministicAcrossRunsAndThreadCounts) {
  CameraIntrinsics vga;
  vga.width = 640;
  vga.height = 480;
  vga.fx *= 2;
  vga.fy *= 2;
  vga.cx = 320;
  vga.cy = 240;
  SceneState scene = FrontalScene("tiger_grasp");
  scene.hand_pose.dofs[4] = 0.5;
  Primitive wall;
  wall.type = Primitive::Type::kPlane;
  wall.center = {0, 0, 600};
  wall.normal = {0, 0.2, -1};
  wall.object_id = kObjectBackground;
  Primitive ball;
  ball.center = {30, 0, 330};
  ball.radius = 25;
  scene.primitives = {wall, ball};
  RenderedFrame one_thread, again, two_threads;
  HandFrameRenderer single(DefaultRig(), vga, 1);
  single.Render(scene, AllOutputs(), &one_thread);
  single.Render(FrontalScene("fist"), AllOutputs(), &again);  // a different frame between
  single.Render(scene, AllOutputs(), &again);
  HandFrameRenderer(DefaultRig(), vga, 2).Render(scene, AllOutputs(), &two_threads);
  for (const RenderedFrame* other : {&again, &two_threads}) {
    EXPECT_TRUE(BitwiseEqual(one_thread.depth_mm, other->depth_mm));
    EXPECT_TRUE(BitwiseEqual(one_thread.depth_16u, other->depth_16u));
    EXPECT_TRUE(BitwiseEqual(one_thread.labels, other->labels));
    EXPECT_TRUE(BitwiseEqual(one_thread.object_ids, other->object_ids));
    EXPECT_TRUE(BitwiseEqual(one_thread.normals, other->normals));
  }
}

}  // namespace
}  // namespace handloop::sim

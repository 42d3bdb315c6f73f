// Renders a posed, skinned hand (plus scene primitives) seen by a posed camera, and
// the ground truth of the frame: the simulator's per-frame pipeline.
#ifndef HANDLOOP_SIM_HAND_FRAME_RENDERER_H_
#define HANDLOOP_SIM_HAND_FRAME_RENDERER_H_

#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "sim/camera.h"
#include "sim/hand_pose.h"
#include "sim/hand_rig.h"
#include "sim/render.h"

namespace handloop::sim {

struct FrameGroundTruth {
  std::array<Eigen::Vector3d, kNumKeypoints> keypoints_camera;  // mm, camera frame
  std::array<Eigen::Vector2d, kNumKeypoints> keypoints_pixels;  // pixel coordinates
};

// The scene of one frame. The hand pose and primitives are in the world frame; the
// camera sees them through camera_from_world (the identity for a camera at the world
// origin looking down +z, the desktop default).
struct SceneState {
  HandPose hand_pose;
  Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
  std::vector<Primitive> primitives;  // world frame
};

class HandFrameRenderer {
 public:
  // Keeps a reference to rig: it must outlive the renderer.
  HandFrameRenderer(const HandRig& rig, const CameraIntrinsics& intrinsics, int threads = 1);

  // Skins the hand into the camera frame, refits, and renders. Returns the keypoints.
  FrameGroundTruth Render(const SceneState& scene, const RenderOutputs& outputs,
                          RenderedFrame* frame);

  const DepthRenderer& depth_renderer() const { return renderer_; }

 private:
  const HandRig& rig_;
  DepthRenderer renderer_;
};

// Moves a world-frame primitive into the camera frame.
Primitive TransformPrimitive(const Primitive& primitive, const Eigen::Isometry3d& transform);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_HAND_FRAME_RENDERER_H_

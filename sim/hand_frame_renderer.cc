#include "sim/hand_frame_renderer.h"

#include "sim/skinning.h"

namespace handloop::sim {

HandFrameRenderer::HandFrameRenderer(const HandRig& rig, const CameraIntrinsics& intrinsics,
                                     int threads)
    : rig_(rig),
      renderer_(intrinsics, rig.mesh.triangles, static_cast<int>(rig.mesh.vertices.size()),
                rig.labels, threads) {}

FrameGroundTruth HandFrameRenderer::Render(const SceneState& scene, const RenderOutputs& outputs,
                                           RenderedFrame* frame) {
  // Skinning straight into the camera frame spares a second pass over the vertices.
  const PosedSkeleton skeleton = PoseSkeleton(rig_, scene.hand_pose, scene.camera_from_world);
  SkinVertices(rig_, skeleton, renderer_.MutableVertices());
  renderer_.CommitVertices();
  std::vector<Primitive> primitives;
  primitives.reserve(scene.primitives.size());
  for (const Primitive& primitive : scene.primitives) {
    primitives.push_back(TransformPrimitive(primitive, scene.camera_from_world));
  }
  renderer_.SetPrimitives(std::move(primitives));
  renderer_.Render(outputs, frame);

  FrameGroundTruth truth;
  truth.keypoints_camera = Keypoints(skeleton);
  for (int k = 0; k < kNumKeypoints; ++k) {
    truth.keypoints_pixels[k] = renderer_.intrinsics().Project(truth.keypoints_camera[k]);
  }
  return truth;
}

Primitive TransformPrimitive(const Primitive& primitive, const Eigen::Isometry3d& transform) {
  Primitive moved = primitive;
  moved.center = transform * primitive.center;
  moved.end = transform * primitive.end;
  moved.normal = transform.linear() * primitive.normal;
  moved.rotation = transform.linear() * primitive.rotation;
  return moved;
}

}  // namespace handloop::sim

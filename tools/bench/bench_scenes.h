// The scenes the benchmarks share: the default hand and a pose cycle at 400 mm.
#ifndef HANDLOOP_TOOLS_BENCH_BENCH_SCENES_H_
#define HANDLOOP_TOOLS_BENCH_BENCH_SCENES_H_

#include <cmath>
#include <vector>

#include "sim/camera.h"
#include "sim/hand_frame_renderer.h"
#include "sim/hand_pose.h"
#include "sim/hand_rig.h"
#include "sim/mesh_generator.h"

namespace handloop::sim {

// The default right hand, generated once.
inline const HandRig& DefaultRig() {
  static const HandRig rig = BuildRig(GenerateHandMesh(HandShape(), Side::kRight), Side::kRight);
  return rig;
}

// A 32-frame open-to-fist cycle at 400 mm with a little roll, so every frame refits
// the BVH to new vertices.
inline std::vector<SceneState> PoseCycle() {
  const HandPose open = *FindNamedPose("open");
  const HandPose fist = *FindNamedPose("fist");
  std::vector<SceneState> scenes;
  constexpr int kFrames = 32;
  for (int i = 0; i < kFrames; ++i) {
    const double t = 0.5 - 0.5 * std::cos(2.0 * M_PI * i / kFrames);
    SceneState scene;
    for (int dof = 0; dof < kNumDofs; ++dof) {
      scene.hand_pose.dofs[dof] = (1 - t) * open.dofs[dof] + t * fist.dofs[dof];
    }
    scene.hand_pose.dofs[2] = 400.0;
    scene.hand_pose.dofs[5] = 0.3 * t;
    scenes.push_back(scene);
  }
  return scenes;
}

// The Senz3D intrinsics scaled to another image size.
inline CameraIntrinsics ScaledIntrinsics(int width, int height) {
  CameraIntrinsics intrinsics;
  intrinsics.fx *= width / 320.0;
  intrinsics.fy *= height / 240.0;
  intrinsics.cx = width / 2.0;
  intrinsics.cy = height / 2.0;
  intrinsics.width = width;
  intrinsics.height = height;
  return intrinsics;
}

}  // namespace handloop::sim

#endif  // HANDLOOP_TOOLS_BENCH_BENCH_SCENES_H_

// Poses the named fist on a generated hand through the installed handloop::sim.
#include <cstdio>

#include "sim/hand_pose.h"
#include "sim/hand_rig.h"
#include "sim/mesh_generator.h"
#include "sim/skinning.h"

int main() {
  using namespace handloop::sim;
  const HandRig rig = BuildRig(GenerateHandMesh(HandShape(), Side::kRight), Side::kRight);
  const PosedSkeleton fist = PoseSkeleton(rig, *FindNamedPose("fist"));
  const double tip_to_wrist =
      (fist.joint_positions[kMiddleTip] - fist.joint_positions[kWrist]).norm();
  std::printf("middle tip to wrist in a fist: %.1f mm\n", tip_to_wrist);
  return tip_to_wrist < HandLength(rig.mesh) ? 0 : 1;
}

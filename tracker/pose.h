// The tracker's 26 pose DOFs (DESIGN.md): 3 translations (mm), 3 global rotations
// (radians, Euler x-y-z about fixed axes, R = Rz Ry Rx), then 20 joint angles. The
// names, order, sign convention (positive flexion curls toward the palm, positive
// abduction spreads toward the thumb) and limits match the simulator's, so a pose
// means the same on both sides; the tracker keeps its own copy, since it may not
// include sim/ headers.
#ifndef HANDLOOP_TRACKER_POSE_H_
#define HANDLOOP_TRACKER_POSE_H_

#include <Eigen/Core>
#include <array>
#include <string_view>

namespace handloop::tracker {

inline constexpr int kNumDofs = 26;
inline constexpr int kNumKeypoints = 21;

using Pose = Eigen::Matrix<double, kNumDofs, 1>;
using PoseGradient = Eigen::Matrix<double, kNumDofs, 1>;

enum Dof : int {
  kGlobalTx = 0, kGlobalTy, kGlobalTz, kGlobalRx, kGlobalRy, kGlobalRz,
  kThumbCmcFlex, kThumbCmcAbd, kThumbMcpFlex, kThumbIpFlex,
  kIndexMcpFlex, kIndexMcpAbd, kIndexPipFlex, kIndexDipFlex,
  kMiddleMcpFlex, kMiddleMcpAbd, kMiddlePipFlex, kMiddleDipFlex,
  kRingMcpFlex, kRingMcpAbd, kRingPipFlex, kRingDipFlex,
  kPinkyMcpFlex, kPinkyMcpAbd, kPinkyPipFlex, kPinkyDipFlex,
};

struct DofInfo {
  std::string_view name;  // as the simulator's, e.g. "index_mcp_flex"
  double lower;           // limits: mm for translations, radians otherwise
  double upper;
};

const DofInfo& GetDofInfo(int dof);
bool IsTranslation(int dof);

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_POSE_H_

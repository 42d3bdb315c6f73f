#include "tracker/pose.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace handloop::tracker {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = M_PI / 180.0;

// The simulator's anatomical ranges (sim/hand_pose.cc), in degrees.
constexpr DofInfo Angle(std::string_view name, double lower_deg, double upper_deg) {
  return {name, lower_deg * kDeg, upper_deg * kDeg};
}

constexpr std::array<DofInfo, kNumDofs> kDofs = {{
    {"global_tx", -kInf, kInf},        {"global_ty", -kInf, kInf},
    {"global_tz", -kInf, kInf},        {"global_rx", -kInf, kInf},
    {"global_ry", -kInf, kInf},        {"global_rz", -kInf, kInf},
    Angle("thumb_cmc_flex", -25, 55),  Angle("thumb_cmc_abd", -20, 70),
    Angle("thumb_mcp_flex", -15, 70),  Angle("thumb_ip_flex", -20, 90),
    Angle("index_mcp_flex", -30, 95),  Angle("index_mcp_abd", -30, 30),
    Angle("index_pip_flex", -5, 115),  Angle("index_dip_flex", -15, 95),
    Angle("middle_mcp_flex", -30, 95), Angle("middle_mcp_abd", -30, 30),
    Angle("middle_pip_flex", -5, 115), Angle("middle_dip_flex", -15, 95),
    Angle("ring_mcp_flex", -30, 95),   Angle("ring_mcp_abd", -30, 30),
    Angle("ring_pip_flex", -5, 115),   Angle("ring_dip_flex", -15, 95),
    Angle("pinky_mcp_flex", -30, 95),  Angle("pinky_mcp_abd", -30, 30),
    Angle("pinky_pip_flex", -5, 115),  Angle("pinky_dip_flex", -15, 95),
}};

}  // namespace

const DofInfo& GetDofInfo(int dof) {
  if (dof < 0 || dof >= kNumDofs)
    throw std::out_of_range("GetDofInfo: no DOF " + std::to_string(dof));
  return kDofs[dof];
}

bool IsTranslation(int dof) { return dof >= kGlobalTx && dof <= kGlobalTz; }

}  // namespace handloop::tracker

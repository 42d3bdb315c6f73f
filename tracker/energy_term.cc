#include "tracker/energy_term.h"

#include <array>
#include <cstdint>

namespace handloop::tracker {

void AddCentreGradients(const EnergyState& state,
                        const std::vector<Eigen::Vector3d>& d_value_d_centres,
                        PoseGradient* gradient) {
  // Bit j: the DOF moves joint j (DofMovesJoint, checked once rather than per call).
  static const std::array<std::uint32_t, kNumDofs> kMoved = [] {
    std::array<std::uint32_t, kNumDofs> moved{};
    for (int dof = 0; dof < kNumDofs; ++dof) {
      for (int joint = 0; joint < kNumJoints; ++joint) {
        if (DofMovesJoint(dof, joint)) moved[dof] |= 1u << joint;
      }
    }
    return moved;
  }();
  // sum_h d_h . (axis x (c_h - o)) = axis . (sum_h c_h x d_h - o x sum_h d_h): per joint
  // the force sum_h d_h and torque sum_h c_h x d_h of its Gaussians, then per DOF the
  // sums over the joints it moves.
  const std::vector<PosedGaussian>& gaussians = *state.gaussians;
  std::array<Eigen::Vector3d, kNumJoints> force, torque;
  for (int joint = 0; joint < kNumJoints; ++joint) force[joint] = torque[joint] = {0, 0, 0};
  std::uint32_t touched = 0;
  for (size_t h = 0; h < gaussians.size(); ++h) {
    const Eigen::Vector3d& d_centre = d_value_d_centres[h];
    if (d_centre.isZero(0.0)) continue;
    const int joint = gaussians[h].joint;
    force[joint] += d_centre;
    torque[joint] += gaussians[h].center.cross(d_centre);
    touched |= 1u << joint;
  }
  for (int dof = 0; dof < kNumDofs; ++dof) {
    std::uint32_t joints = kMoved[dof] & touched;
    if (!joints) continue;
    Eigen::Vector3d f(0, 0, 0), t(0, 0, 0);
    for (int joint = 0; joints; ++joint, joints >>= 1) {
      if (!(joints & 1u)) continue;
      f += force[joint];
      t += torque[joint];
    }
    const Eigen::Vector3d& axis = state.posed->dof_axis[dof];
    (*gradient)[dof] +=
        IsTranslation(dof) ? axis.dot(f) : axis.dot(t - state.posed->dof_origin[dof].cross(f));
  }
}

}  // namespace handloop::tracker

#include "tracker/energy_term.h"

namespace handloop::tracker {

void AddCentreGradients(const EnergyState& state,
                        const std::vector<Eigen::Vector3d>& d_value_d_centres,
                        PoseGradient* gradient) {
  const std::vector<PosedGaussian>& gaussians = *state.gaussians;
  for (size_t h = 0; h < gaussians.size(); ++h) {
    const Eigen::Vector3d& d_centre = d_value_d_centres[h];
    if (d_centre.isZero(0.0)) continue;
    const PosedGaussian& gaussian = gaussians[h];
    for (int dof = 0; dof < kNumDofs; ++dof) {
      if (!DofMovesJoint(dof, gaussian.joint)) continue;
      const Eigen::Vector3d& axis = state.posed->dof_axis[dof];
      // d centre / d dof: the translation's axis, or axis x (centre - origin).
      const Eigen::Vector3d velocity =
          IsTranslation(dof) ? axis : axis.cross(gaussian.center - state.posed->dof_origin[dof]);
      (*gradient)[dof] += d_centre.dot(velocity);
    }
  }
}

}  // namespace handloop::tracker

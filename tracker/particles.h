// Pose particles (paper section 5; DESIGN.md): start poses for one frame, extrapolated
// from the two previous poses with per-DOF factors,
//   P_i = Theta^{t-1} + alpha_ij (Theta^{t-1} - Theta^{t-2}).
// Each particle names the energy it is optimized with, so the detection-guided
// particle of the paper's late fusion (issue 6) slots in beside the depth-only ones.
#ifndef HANDLOOP_TRACKER_PARTICLES_H_
#define HANDLOOP_TRACKER_PARTICLES_H_

#include <cstdint>
#include <vector>

#include "tracker/pose.h"
#include "tracker/tracker_config.h"

namespace handloop::tracker {

enum class ParticleEnergy { kDepthOnly, kDetectionGuided };

struct Particle {
  Pose start = Pose::Zero();
  ParticleEnergy energy = ParticleEnergy::kDepthOnly;
};

// config.count particles for frame `frame`: particle 0 with alpha = alpha_mean for
// every DOF, the others with alpha_ij ~ N(alpha_mean, alpha_sigma^2) drawn as a pure
// function of (seed, frame, i, j). All depth-only: the Tracker names the
// detection-guided ones (late fusion, the last of the set).
std::vector<Particle> ExtrapolatedParticles(const Pose& previous, const Pose& before_previous,
                                            const ParticleConfig& config, std::int64_t frame);

// Which particle wins a frame (paper section 5, with the win margin of
// tracker/LATE_FUSION.md).
struct ParticleChoice {
  int winner = -1;       // -1: no particle is usable
  int best_guided = -1;  // the best usable detection-guided particle; -1: none
};

// energies[i]: particle i's final depth-only energy, NaN (or any non-finite value)
// when its result is unusable. The winner is the best depth-only particle, unless the
// best guided one's energy less guided_win_margin is above it (or no depth-only
// particle is usable). Among equal energies the lower index is taken.
// Throws std::invalid_argument when the sizes differ.
ParticleChoice ChooseParticle(const std::vector<Particle>& particles,
                              const std::vector<double>& energies, double guided_win_margin);

// A standard normal number, a pure function of its four arguments (splitmix64 hashing
// and Box-Muller): reproducible anywhere, independent of any generator's state.
double HashedNormal(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c);

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_PARTICLES_H_

#include "tracker/particles.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tracker/internal/splitmix.h"

namespace handloop::tracker {
namespace {

using internal::SplitMix64;

// (0, 1]: never 0, so the logarithm below is finite.
double Unit(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 1.0) * 0x1.0p-53; }

}  // namespace

double HashedNormal(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  const std::uint64_t h1 = SplitMix64(SplitMix64(SplitMix64(SplitMix64(seed) ^ a) ^ b) ^ c);
  const std::uint64_t h2 = SplitMix64(h1);
  return std::sqrt(-2.0 * std::log(Unit(h1))) * std::cos(2.0 * M_PI * Unit(h2));
}

std::vector<Particle> ExtrapolatedParticles(const Pose& previous, const Pose& before_previous,
                                            const ParticleConfig& config, std::int64_t frame) {
  std::vector<Particle> particles(static_cast<size_t>(std::max(config.count, 0)));
  const Pose velocity = previous - before_previous;
  for (size_t i = 0; i < particles.size(); ++i) {
    for (int dof = 0; dof < kNumDofs; ++dof) {
      const double alpha =
          i == 0
              ? config.alpha_mean
              : config.alpha_mean + config.alpha_sigma *
                                        HashedNormal(config.seed, static_cast<std::uint64_t>(frame),
                                                     i, static_cast<std::uint64_t>(dof));
      particles[i].start[dof] = previous[dof] + alpha * velocity[dof];
    }
  }
  return particles;
}

ParticleChoice ChooseParticle(const std::vector<Particle>& particles,
                              const std::vector<double>& energies, double guided_win_margin) {
  if (particles.size() != energies.size()) {
    throw std::invalid_argument("ChooseParticle: " + std::to_string(particles.size()) +
                                " particles but " + std::to_string(energies.size()) + " energies");
  }
  int best_depth_only = -1;
  ParticleChoice choice;
  for (size_t i = 0; i < particles.size(); ++i) {
    if (!std::isfinite(energies[i])) continue;
    int& best =
        particles[i].energy == ParticleEnergy::kDepthOnly ? best_depth_only : choice.best_guided;
    if (best < 0 || energies[i] > energies[best]) best = static_cast<int>(i);
  }
  choice.winner = best_depth_only;
  if (choice.best_guided >= 0 &&
      (best_depth_only < 0 ||
       energies[choice.best_guided] - guided_win_margin > energies[best_depth_only])) {
    choice.winner = choice.best_guided;
  }
  return choice;
}

}  // namespace handloop::tracker

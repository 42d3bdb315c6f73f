#include "tracker/particles.h"

#include <gtest/gtest.h>

#include <cmath>

namespace handloop::tracker {
namespace {

TEST(ParticlesTest, ParticleZeroExtrapolatesAtTheMeanFactor) {
  Pose before = Pose::Zero(), previous = Pose::Zero();
  for (int dof = 0; dof < kNumDofs; ++dof) {
    before[dof] = 0.01 * dof;
    previous[dof] = 0.03 * dof;
  }
  ParticleConfig config;
  config.count = 3;
  config.alpha_mean = 0.5;
  const std::vector<Particle> particles = ExtrapolatedParticles(previous, before, config, 7);
  ASSERT_EQ(particles.size(), 3u);
  for (int dof = 0; dof < kNumDofs; ++dof) {
    EXPECT_DOUBLE_EQ(particles[0].start[dof], 0.03 * dof + 0.5 * 0.02 * dof);
  }
  EXPECT_NE(particles[1].start, particles[2].start);
  for (const Particle& p : particles) EXPECT_EQ(p.energy, ParticleEnergy::kDepthOnly);
  // Without motion every particle is the previous pose.
  for (const Particle& p : ExtrapolatedParticles(previous, previous, config, 7)) {
    EXPECT_EQ(p.start, previous);
  }
}

TEST(ParticlesTest, FactorsArePureFunctionsOfSeedFrameParticleAndDof) {
  ParticleConfig config;
  config.count = 4;
  const Pose before = Pose::Zero(), previous = Pose::Ones();
  const auto a = ExtrapolatedParticles(previous, before, config, 3);
  const auto b = ExtrapolatedParticles(previous, before, config, 3);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].start, b[i].start);
  EXPECT_NE(ExtrapolatedParticles(previous, before, config, 4)[1].start, a[1].start);
  config.seed = 2;
  EXPECT_NE(ExtrapolatedParticles(previous, before, config, 3)[1].start, a[1].start);
}

TEST(ParticlesTest, HashedNormalIsStandardNormal) {
  const int n = 200000;
  double sum = 0.0, sum_squares = 0.0, within_one = 0.0;
  for (int i = 0; i < n; ++i) {
    const double z = HashedNormal(11, i, 2, 3);
    ASSERT_TRUE(std::isfinite(z));
    sum += z;
    sum_squares += z * z;
    within_one += std::abs(z) < 1.0;
  }
  // Five standard errors of each estimate.
  EXPECT_NEAR(sum / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(sum_squares / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(within_one / n, 0.682689, 5.0 * std::sqrt(0.6827 * 0.3173 / n));
}

}  // namespace
}  // namespace handloop::tracker

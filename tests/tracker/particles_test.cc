#include "tracker/particles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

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

std::vector<Particle> DepthOnlyThenGuided(int depth_only, int guided) {
  std::vector<Particle> particles(depth_only + guided);
  for (int i = depth_only; i < depth_only + guided; ++i) {
    particles[i].energy = ParticleEnergy::kDetectionGuided;
  }
  return particles;
}

// Energies that are sums of powers of two, so the margin's subtraction is exact.
TEST(ParticlesTest, AGuidedParticleWinsOnlyByMoreThanTheMargin) {
  const std::vector<Particle> particles = DepthOnlyThenGuided(2, 1);
  const ParticleChoice below = ChooseParticle(particles, {0.25, 0.5, 0.625}, 0.25);
  EXPECT_EQ(below.winner, 1);
  EXPECT_EQ(below.best_guided, 2);
  EXPECT_EQ(ChooseParticle(particles, {0.25, 0.5, 0.75}, 0.25).winner, 1);  // exactly the margin
  EXPECT_EQ(ChooseParticle(particles, {0.25, 0.5, 0.875}, 0.25).winner, 2);
  EXPECT_EQ(ChooseParticle(particles, {0.25, 0.5, 0.5}, 0.0).winner, 1);  // a tie: depth-only
  EXPECT_EQ(ChooseParticle(particles, {0.25, 0.5, 0.5 + 0x1p-20}, 0.0).winner, 2);
}

TEST(ParticlesTest, TheChoiceSkipsUnusableParticlesAndTakesTheLowerIndexOnTies) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Particle> mixed = DepthOnlyThenGuided(2, 2);
  EXPECT_EQ(ChooseParticle(mixed, {0.5, 0.5, 0.25, 0.25}, 0.0).winner, 0);
  EXPECT_EQ(ChooseParticle(mixed, {0.5, 0.5, 0.25, 0.25}, 0.0).best_guided, 2);
  EXPECT_EQ(ChooseParticle(mixed, {nan, 0.25, 0.5, inf}, 0.0).winner, 2);
  // No usable depth-only particle: the best guided one wins, whatever the margin.
  EXPECT_EQ(ChooseParticle(mixed, {nan, -inf, 0.25, 0.5}, 1.0).winner, 3);
  const ParticleChoice none = ChooseParticle(mixed, {nan, nan, nan, nan}, 0.0);
  EXPECT_EQ(none.winner, -1);
  EXPECT_EQ(none.best_guided, -1);
  // Depth-only alone, and guided alone (the ablation), ignore the margin.
  EXPECT_EQ(ChooseParticle(DepthOnlyThenGuided(3, 0), {0.25, 0.75, 0.5}, 1.0).winner, 1);
  const ParticleChoice all_guided = ChooseParticle(DepthOnlyThenGuided(0, 2), {0.25, 0.5}, 1.0);
  EXPECT_EQ(all_guided.winner, 1);
  EXPECT_EQ(all_guided.best_guided, 1);
  EXPECT_THROW(ChooseParticle(mixed, {0.5}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace handloop::tracker

#include "tracker/internal/simd_target.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "tests/tracker/simulated_frames.h"
#include "tests/tracker/small_forest.h"
#include "tracker/energy.h"
#include "tracker/internal/gaussian_row.h"
#include "tracker/tracker.h"

namespace handloop::tracker {
namespace {

using internal::LoopTarget;

// The frames of `sequence` tracked with `config` by the given build of the pair loops.
std::vector<TrackResult> TrackWith(LoopTarget target, const TrackerConfig& config,
                                   const FrameSequence& sequence) {
  const LoopTarget before = internal::ActiveLoopTarget();
  internal::SetLoopTargetForTesting(target);
  EXPECT_EQ(internal::ActiveLoopTarget(), target);
  std::vector<TrackResult> results;
  Tracker tracker(CameraIntrinsics(), config, SmallTestForest());
  for (size_t i = 0; i < sequence.depth.size(); ++i) {
    results.push_back(tracker.Track(sequence.depth[i], i / 60.0));
  }
  internal::SetLoopTargetForTesting(before);
  return results;
}

// The AVX2 build rounds as the baseline build (no FMA): every path of the pair loops
// (the depth factor, the label factor, the exclusivity's scatter and weighting, the
// lattice tables, the image's self-overlap) gives the same bits, so results do not
// depend on the CPU.
TEST(SimdTargetTest, Avx2LoopsTrackBitwiseAsTheBaseline) {
  if (!internal::Avx2LoopsAvailable()) {
    GTEST_SKIP() << "no AVX2 build of the pair loops here, or the CPU has no AVX2";
  }
  const FrameSequence sequence = Interpolated(NamedPoseScene("open", 40, 420, 0.1),
                                              NamedPoseScene("count_3", 0, 380, -0.4), 12);
  TrackerConfig late_fusion;  // the default
  TrackerConfig anatomical = DepthOnlyConfig();
  const EnergySettings settings = AnatomicalEnergy();
  anatomical.weights = settings.weights;
  anatomical.energy_options = settings.options;
  for (const TrackerConfig& config : {late_fusion, anatomical}) {
    const std::vector<TrackResult> baseline = TrackWith(LoopTarget::kBaseline, config, sequence);
    const std::vector<TrackResult> avx2 = TrackWith(LoopTarget::kAvx2, config, sequence);
    ExpectSameResults(baseline, avx2);
    ASSERT_FALSE(baseline.empty());
    EXPECT_GT(baseline.back().counters.gaussian_pairs, 0);
  }
}

// The lattice table rows bit for bit, padding included, from short rows (one exp an
// entry) to long ones (the AVX2 build's two recurrences at once).
TEST(SimdTargetTest, Avx2GaussianRowsAreTheBaselines) {
  if (!internal::Avx2LoopsAvailable()) {
    GTEST_SKIP() << "no AVX2 build of the pair loops here, or the CPU has no AVX2";
  }
  std::mt19937_64 random(7);
  const auto uniform = [&](double low, double high) {
    return low + (high - low) * ((random() >> 11) * (1.0 / 9007199254740992.0));
  };
  const int size = 400 + internal::kGaussianRowPadding;
  std::vector<double> baseline(size), avx2(size);
  for (int trial = 0; trial < 2000; ++trial) {
    const double step = std::vector<double>{1.0, 2.0, 4.0, 8.0, 16.0}[trial % 5];
    const double centre = uniform(-50.0, 350.0), a = uniform(0.0005, 0.5);
    const double reach = std::sqrt(uniform(1.0, 30.0) / a);
    const int first = static_cast<int>(uniform(0.0, 20.0));
    const int n = static_cast<int>(uniform(1.0, 400.0));
    std::fill(baseline.begin(), baseline.end(), -1.0);
    std::fill(avx2.begin(), avx2.end(), -1.0);
    internal::baseline::FillGaussianRow(centre, -2.5, step, first, n, a, reach, baseline.data());
    internal::avx2::FillGaussianRow(centre, -2.5, step, first, n, a, reach, avx2.data());
    ASSERT_EQ(std::memcmp(baseline.data(), avx2.data(), size * sizeof(double)), 0)
        << "trial " << trial << ": centre " << centre << ", step " << step << ", n " << n;
  }
}

TEST(SimdTargetTest, TheBaselineCanAlwaysBeChosen) {
  const LoopTarget before = internal::ActiveLoopTarget();
  internal::SetLoopTargetForTesting(LoopTarget::kBaseline);
  EXPECT_EQ(internal::ActiveLoopTarget(), LoopTarget::kBaseline);
  internal::SetLoopTargetForTesting(LoopTarget::kAvx2);
  EXPECT_EQ(internal::ActiveLoopTarget(),
            internal::Avx2LoopsAvailable() ? LoopTarget::kAvx2 : LoopTarget::kBaseline);
  internal::SetLoopTargetForTesting(before);
}

}  // namespace
}  // namespace handloop::tracker

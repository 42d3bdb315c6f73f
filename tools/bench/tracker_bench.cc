// The tracker's per-frame stages on a fixed simulated frame.
//
// Stable names:
//   BM_Quadtree: the depth as Gaussians (DepthGaussiansBuilder, as the tracker runs it
//     per frame) with the default config (volume 150-600 mm, 3 x 3 median, quads 16
//     down to 1) on one frame of the default hand, open, at 400 mm in front of a wall
//     at 700 mm (outside the volume), measured with the `senz3d` profile; counters
//     `leaves` and `pixels` (valid pixels after the filter, all inside leaves).
//   BM_Quadtree/no_median: the same without the median filter (median_kernel 1).
//   BM_Quadtree/min2: the same with min_quad_size 2.
//   BM_Quadtree/free_function: ComputeDepthGaussians, which allocates its images per
//     call; what that costs depends on the allocator's state (fresh pages are slow).
//   BM_EnergyGradient: one evaluation of the full energy (equation 2) and its analytic
//     gradient on that frame's Gaussians, at the true pose; counter `pairs` (model /
//     image Gaussian pairs evaluated, including the collision pairs).
//   BM_EnergyValue: the same without the gradient.
//   BM_EnergyGradient/anatomical, BM_EnergyValue/anatomical: the same with
//     AnatomicalEnergy() (energy.h) instead of the paper's.
//   BM_SimilaritySetImage: SimilarityTerm::SetImage on that frame's Gaussians (the
//     index over them and the normalization E(C_I, C_I), once per frame), including
//     the copy of the Gaussians it takes; counter `gaussians`.
#include <benchmark/benchmark.h>

#include "sim/simulated_camera.h"
#include "tools/bench/bench_scenes.h"
#include "tracker/depth_gaussians.h"
#include "tracker/energy.h"

namespace handloop::sim {
namespace {

const cv::Mat& HandBeforeWallFrame() {
  static const cv::Mat depth = [] {
    SimulatedCamera camera(DefaultRig(), CameraIntrinsics(), LoadSensorProfile("senz3d").parameters,
                           /*seed=*/1);
    SceneState scene = PoseCycle().front();  // open, 400 mm
    Primitive wall;
    wall.type = Primitive::Type::kPlane;
    wall.center = Eigen::Vector3d(0, 0, 700);
    wall.normal = -Eigen::Vector3d::UnitZ();
    wall.object_id = kObjectBackground;
    scene.primitives = {wall};
    CapturedFrame frame;
    camera.Capture(scene, 0, 0.0, &frame);
    return frame.sensor.depth;
  }();
  return depth;
}

void Quadtree(benchmark::State& state, tracker::DepthGaussiansConfig config, bool reuse) {
  const cv::Mat& depth = HandBeforeWallFrame();
  tracker::DepthGaussiansBuilder builder(config);
  tracker::DepthGaussians result;
  for (auto _ : state) {
    if (reuse) {
      builder.Compute(depth, &result);
    } else {
      result = tracker::ComputeDepthGaussians(depth, config);
    }
    benchmark::DoNotOptimize(result.gaussians.data());
  }
  state.counters["leaves"] = static_cast<double>(result.stats.leaves);
  state.counters["pixels"] = static_cast<double>(result.stats.pixels_used);
}

void EnergyEvaluation(benchmark::State& state, bool with_gradient,
                      const tracker::EnergySettings& settings) {
  const tracker::HandModel model = tracker::DefaultHandModel();
  tracker::Energy energy(model, tracker::CameraIntrinsics(),
                         std::make_shared<tracker::DepthSimilarityFactor>(), settings.weights, 12.0,
                         settings.options);
  energy.SetImage(
      tracker::ComputeDepthGaussians(HandBeforeWallFrame(), tracker::DepthGaussiansConfig())
          .gaussians);
  tracker::Pose pose;
  const SceneState scene = PoseCycle().front();
  for (int dof = 0; dof < tracker::kNumDofs; ++dof) pose[dof] = scene.hand_pose.dofs[dof];
  tracker::PoseGradient gradient;
  for (auto _ : state) {
    benchmark::DoNotOptimize(energy.Evaluate(pose, with_gradient ? &gradient : nullptr));
  }
  state.counters["pairs"] = static_cast<double>(energy.counters().gaussian_pairs) /
                            static_cast<double>(energy.counters().evaluations);
}

void SimilaritySetImage(benchmark::State& state) {
  const std::vector<tracker::ImageGaussian> image =
      tracker::ComputeDepthGaussians(HandBeforeWallFrame(), tracker::DepthGaussiansConfig())
          .gaussians;
  tracker::SimilarityTerm term(tracker::CameraIntrinsics(),
                               std::make_shared<tracker::DepthSimilarityFactor>());
  for (auto _ : state) {
    term.SetImage(image);
    benchmark::DoNotOptimize(term.normalization());
  }
  state.counters["gaussians"] = static_cast<double>(image.size());
}

const bool kTrackerBenchmarksRegistered = [] {
  const tracker::EnergySettings paper = tracker::PaperEnergy();
  const tracker::EnergySettings anatomical = tracker::AnatomicalEnergy();
  benchmark::RegisterBenchmark("BM_EnergyGradient", EnergyEvaluation, true, paper)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_EnergyValue", EnergyEvaluation, false, paper)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_EnergyGradient/anatomical", EnergyEvaluation, true, anatomical)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_EnergyValue/anatomical", EnergyEvaluation, false, anatomical)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_SimilaritySetImage", SimilaritySetImage)
      ->Unit(benchmark::kMicrosecond);
  tracker::DepthGaussiansConfig no_median, min2;
  no_median.median_kernel = 1;
  min2.min_quad_size = 2;
  const tracker::DepthGaussiansConfig defaults;
  benchmark::RegisterBenchmark("BM_Quadtree", Quadtree, defaults, true)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Quadtree/no_median", Quadtree, no_median, true)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Quadtree/min2", Quadtree, min2, true)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Quadtree/free_function", Quadtree, defaults, false)
      ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
}  // namespace handloop::sim

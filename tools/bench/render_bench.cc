// Depth renderer benchmarks on a deforming ~10k-triangle sphere at hand distance.
//
// BM_RenderRefitSphere is the per-frame pipeline on a mesh with a known, convex
// silhouette (a vertex write stands in for skinning, then BVH refit, depth + labels):
// the renderer alone, independent of the hand generator. BM_RenderClean
// (render_clean_bench.cc) is the same pipeline on the real hand. BM_CommitSphereVertices
// and BM_RenderSphereNoRefit split the 320x240 figure. fps = frames per wall-clock
// second; rays_per_second counts rays cast per wall-clock second of the whole frame.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "sim/camera.h"
#include "sim/render.h"
#include "tests/sim/render_test_scenes.h"

namespace handloop::sim {
namespace {

constexpr int kSphereFrequency = 22;  // 20 * 22^2 = 9680 triangles
constexpr double kSphereRadius = 60.0;
const Eigen::Vector3d kSphereCenter(0.0, 0.0, 400.0);

struct UnitIcosphere {
  std::vector<Eigen::Vector3d> directions;  // unit vertex directions
  std::vector<Eigen::Vector3i> triangles;
};

// The tests' geodesic sphere, on the unit sphere: the bench scales it per frame.
UnitIcosphere MakeUnitIcosphere(int frequency) {
  testing::TestMesh mesh = testing::Icosphere(frequency, 1.0, Eigen::Vector3d::Zero());
  return {std::move(mesh.vertices), std::move(mesh.triangles)};
}

const UnitIcosphere& BenchSphere() {
  static const UnitIcosphere sphere = MakeUnitIcosphere(kSphereFrequency);
  return sphere;
}

CameraIntrinsics Intrinsics(int width, int height) {
  // The default Senz3D field of view at any resolution.
  const CameraIntrinsics senz3d;
  const double scale = static_cast<double>(width) / senz3d.width;
  CameraIntrinsics intrinsics;
  intrinsics.width = width;
  intrinsics.height = height;
  intrinsics.fx = senz3d.fx * scale;
  intrinsics.fy = senz3d.fy * scale;
  intrinsics.cx = width / 2.0;
  intrinsics.cy = height / 2.0;
  return intrinsics;
}

// Five part labels in latitude bands, so the label lookup does real work.
std::vector<std::uint8_t> BandLabels(const UnitIcosphere& sphere) {
  std::vector<std::uint8_t> labels;
  for (const Eigen::Vector3d& d : sphere.directions) {
    labels.push_back(
        static_cast<std::uint8_t>(1 + std::min(4, static_cast<int>((d.y() + 1.0) * 2.5))));
  }
  return labels;
}

// Frame `frame` of a wobbling, drifting sphere: a cheap stand-in for skinning.
void WriteSphereFrame(const UnitIcosphere& sphere, std::int64_t frame, float* vertices) {
  const double phase = 0.05 * static_cast<double>(frame);
  const Eigen::Vector3d center = kSphereCenter + Eigen::Vector3d(10.0 * std::sin(0.7 * phase),
                                                                 5.0 * std::cos(0.3 * phase), 0.0);
  const double wobble = 3.0 * std::sin(phase);
  for (size_t i = 0; i < sphere.directions.size(); ++i) {
    const Eigen::Vector3d& d = sphere.directions[i];
    const Eigen::Vector3d p = center + (kSphereRadius + wobble * d.x() * d.y()) * d;
    vertices[3 * i + 0] = static_cast<float>(p.x());
    vertices[3 * i + 1] = static_cast<float>(p.y());
    vertices[3 * i + 2] = static_cast<float>(p.z());
  }
}

enum class Stage { kFull, kCommitOnly, kRenderOnly };

void RunSphereBenchmark(benchmark::State& state, int width, int height, int threads, Stage stage,
                        bool background_plane) {
  const UnitIcosphere& sphere = BenchSphere();
  DepthRenderer renderer(Intrinsics(width, height), sphere.triangles,
                         static_cast<int>(sphere.directions.size()), BandLabels(sphere), threads);
  if (background_plane) {
    Primitive plane;
    plane.type = Primitive::Type::kPlane;
    plane.center = {0.0, 0.0, 700.0};
    plane.normal = {0.0, -0.2, 1.0};
    plane.object_id = kObjectBackground;
    renderer.SetPrimitives({plane});
  }
  const RenderOutputs outputs{/*depth=*/true, /*labels=*/true, /*object_ids=*/false,
                              /*normals=*/false};
  RenderedFrame frame;
  WriteSphereFrame(sphere, 0, renderer.MutableVertices());
  renderer.CommitVertices();
  std::int64_t frame_index = 0, rays = 0, hand_hits = 0;
  for (auto _ : state) {
    ++frame_index;
    if (stage != Stage::kRenderOnly) {
      WriteSphereFrame(sphere, frame_index, renderer.MutableVertices());
      renderer.CommitVertices();
    }
    if (stage != Stage::kCommitOnly) {
      renderer.Render(outputs, &frame);
      rays += renderer.stats().rays_cast;
      hand_hits += renderer.stats().hand_hits;
      benchmark::DoNotOptimize(frame.depth_16u.data);
    }
  }
  const auto frames = static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations());
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  if (stage != Stage::kCommitOnly) {
    state.counters["rays_per_second"] =
        benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
    state.counters["rays_per_frame"] = static_cast<double>(rays) / frames;
    state.counters["hand_pixels"] = static_cast<double>(hand_hits) / frames;
  }
  state.counters["triangles"] = static_cast<double>(sphere.triangles.size());
}

void BM_RenderRefitSphere(benchmark::State& state, int width, int height, int threads) {
  RunSphereBenchmark(state, width, height, threads, Stage::kFull, false);
}
void BM_RenderRefitSphereOnPlane(benchmark::State& state, int width, int height) {
  RunSphereBenchmark(state, width, height, 1, Stage::kFull, true);
}
// The two halves of BM_RenderRefitSphere/320x240. They add up to less than the
// whole: Embree's refit rewrites the BVH leaves, so the trace right after a refit
// misses cache, while BM_RenderSphereNoRefit keeps tracing a warm, unchanged BVH.
void BM_CommitSphereVertices(benchmark::State& state) {
  RunSphereBenchmark(state, 320, 240, 1, Stage::kCommitOnly, false);
}
void BM_RenderSphereNoRefit(benchmark::State& state) {
  RunSphereBenchmark(state, 320, 240, 1, Stage::kRenderOnly, false);
}

// Real time: with render threads > 1 the calling thread's CPU time undercounts.
// Names are spelled out (a macro argument would be reformatted with spaces).
const bool kRenderBenchmarksRegistered = [] {
  for (const auto& [width, height] : {std::pair{320, 240}, std::pair{640, 480}}) {
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    for (const int threads : {1, 2}) {
      const std::string name =
          "BM_RenderRefitSphere/" + size + (threads == 2 ? "/render_threads:2" : "");
      benchmark::RegisterBenchmark(name.c_str(), BM_RenderRefitSphere, width, height, threads)
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
    }
  }
  benchmark::RegisterBenchmark("BM_RenderRefitSphereOnPlane/320x240", BM_RenderRefitSphereOnPlane,
                               320, 240)
      ->Unit(benchmark::kMicrosecond)
      ->UseRealTime();
  return true;
}();
BENCHMARK(BM_CommitSphereVertices)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_RenderSphereNoRefit)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
}  // namespace handloop::sim

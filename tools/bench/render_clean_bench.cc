// The renderer's headline figure: skin + refit + depth + labels of the default hand.
//
// Stable names, so later changes compare on the same figure:
//   BM_RenderClean/320x240, BM_RenderClean/640x480 (one render thread) and
//   BM_RenderClean/320x240/2threads, BM_RenderClean/640x480/2threads.
// Each iteration renders the next pose of a 32-frame open-to-fist cycle at 400 mm, so
// the BVH is refitted to new vertices every frame. Counter `fps` = frames per second.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "sim/hand_frame_renderer.h"
#include "sim/skinning.h"
#include "tools/bench/bench_scenes.h"

namespace handloop::sim {
namespace {

void RenderClean(benchmark::State& state, int width, int height, int threads) {
  const CameraIntrinsics intrinsics = ScaledIntrinsics(width, height);
  HandFrameRenderer renderer(DefaultRig(), intrinsics, threads);
  const std::vector<SceneState> scenes = PoseCycle();
  RenderOutputs outputs;  // depth and labels
  RenderedFrame frame;
  size_t next = 0;
  for (auto _ : state) {
    renderer.Render(scenes[next], outputs, &frame);
    benchmark::DoNotOptimize(frame.depth_mm.data);
    next = (next + 1) % scenes.size();
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["triangles"] = static_cast<double>(DefaultRig().mesh.triangles.size());
  state.counters["rays_per_frame"] =
      static_cast<double>(renderer.depth_renderer().stats().rays_cast);
}

// Skinning alone, to split the figure above.
void BM_SkinDefaultHand(benchmark::State& state) {
  const HandRig& rig = DefaultRig();
  const std::vector<SceneState> scenes = PoseCycle();
  std::vector<float> xyz(3 * rig.mesh.vertices.size());
  size_t next = 0;
  for (auto _ : state) {
    SkinVertices(rig, PoseSkeleton(rig, scenes[next].hand_pose), xyz.data());
    benchmark::DoNotOptimize(xyz.data());
    next = (next + 1) % scenes.size();
  }
  state.counters["vertices"] = static_cast<double>(rig.mesh.vertices.size());
}
BENCHMARK(BM_SkinDefaultHand)->Unit(benchmark::kMicrosecond);

const bool kRenderCleanBenchmarksRegistered = [] {
  for (const auto& [width, height] : {std::pair{320, 240}, std::pair{640, 480}}) {
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    for (const int threads : {1, 2}) {
      const std::string name = "BM_RenderClean/" + size + (threads == 2 ? "/2threads" : "");
      benchmark::RegisterBenchmark(name.c_str(), RenderClean, width, height, threads)
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
    }
  }
  return true;
}();

}  // namespace
}  // namespace handloop::sim

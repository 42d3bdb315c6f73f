// Render plus the time-of-flight sensor model: the frames the closed loop feeds the
// tracker.
//
// Stable names:
//   BM_RenderSenz3D/320x240 (one thread; the headline figure, counter `fps`) and
//   BM_RenderSenz3D/320x240/2threads: the default hand (pose cycle at 400 mm) in
//   front of a wall at 700 mm, rendered and measured with the `senz3d` profile.
// The cost split, same scene:
//   .../render_only       the render the sensor needs (depth, object ids, cosines)
//   .../no_supersampling  + the sensor with supersample 1 (amplitude, noise, ranges)
//   .../no_noise          + supersampling, without noise (flying pixels)
//   .../supersample3      the full model with 3 x 3 instead of 2 x 2 sub-rays
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "sim/simulated_camera.h"
#include "tools/bench/bench_scenes.h"

namespace handloop::sim {
namespace {

enum class Variant { kFull, kRenderOnly, kNoSupersampling, kNoNoise, kSupersample3 };

void RenderSenz3D(benchmark::State& state, int width, int height, int threads, Variant variant) {
  const CameraIntrinsics intrinsics = ScaledIntrinsics(width, height);
  SensorProfile profile = LoadSensorProfile("senz3d");
  if (variant == Variant::kNoSupersampling) SetSensorKey("supersample", "1", &profile);
  if (variant == Variant::kSupersample3) SetSensorKey("supersample", "3", &profile);
  if (variant == Variant::kNoNoise) {
    SetSensorKey("depth_noise_mm_at_300mm", "0", &profile);
    SetSensorKey("amplitude_noise", "0", &profile);
  }
  SimulatedCamera camera(DefaultRig(), intrinsics, profile.parameters, /*seed=*/1, threads);
  HandFrameRenderer renderer(DefaultRig(), intrinsics, threads);
  std::vector<SceneState> scenes = PoseCycle();
  Primitive wall;
  wall.type = Primitive::Type::kPlane;
  wall.center = Eigen::Vector3d(0, 0, 700);
  wall.normal = -Eigen::Vector3d::UnitZ();
  wall.object_id = kObjectBackground;
  for (SceneState& scene : scenes) scene.primitives = {wall};
  CapturedFrame frame;
  RenderedFrame rendered;
  std::uint32_t index = 0;
  for (auto _ : state) {
    const SceneState& scene = scenes[index % scenes.size()];
    if (variant == Variant::kRenderOnly) {
      renderer.Render(scene, TimeOfFlightSensor::RequiredOutputs(), &rendered);
      benchmark::DoNotOptimize(rendered.depth_mm.data);
    } else {
      camera.Capture(scene, index, index / 60.0, &frame);
      benchmark::DoNotOptimize(frame.sensor.depth.data);
    }
    ++index;
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  if (variant != Variant::kRenderOnly) {
    const SensorStats& stats = camera.sensor().stats();
    state.counters["edge_pixels"] = static_cast<double>(stats.edge_pixels);
    state.counters["sub_rays"] = static_cast<double>(stats.sub_rays);
    state.counters["valid_pixels"] = static_cast<double>(stats.valid);
  }
}

const bool kSensorBenchmarksRegistered = [] {
  const std::string base = "BM_RenderSenz3D/320x240";
  const std::vector<std::pair<std::string, Variant>> variants = {
      {"", Variant::kFull},
      {"/render_only", Variant::kRenderOnly},
      {"/no_supersampling", Variant::kNoSupersampling},
      {"/no_noise", Variant::kNoNoise},
      {"/supersample3", Variant::kSupersample3}};
  for (const auto& [suffix, variant] : variants) {
    benchmark::RegisterBenchmark((base + suffix).c_str(), RenderSenz3D, 320, 240, 1, variant)
        ->Unit(benchmark::kMicrosecond)
        ->UseRealTime();
  }
  benchmark::RegisterBenchmark((base + "/2threads").c_str(), RenderSenz3D, 320, 240, 2,
                               Variant::kFull)
      ->Unit(benchmark::kMicrosecond)
      ->UseRealTime();
  return true;
}();

}  // namespace
}  // namespace handloop::sim

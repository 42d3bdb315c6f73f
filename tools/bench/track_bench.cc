// The whole tracker per frame (Tracker::Track), one thread.
//
// Stable names:
//   BM_TrackDepthOnly/1particle, /2particles: 10 optimizer iterations per particle
//     (the default config otherwise), tracking the 32-frame open-to-fist PoseCycle
//     rendered once through the `senz3d` profile, frame after frame in a loop; the
//     tracker is initialized on the cycle's first frame before timing. Counters: `fps`
//     (frames per second), `pairs` (Gaussian pairs per frame), `quads` (image
//     Gaussians per frame), `lost` (share of frames lost; 0 expected), `preprocess_us`
//     and `optimize_us` (the tracker's own stage timings, per frame).
//   .../anatomical: the same with the AnatomicalEnergy() settings.
//   .../min_quad2: the same with min_quad_size 2 (no single-pixel quads).
//   BM_TrackLateFusion/2particles, /3particles: late fusion (the last particle on the
//     detection-guided energy), the forest's labels included (counter `label_us`), with
//     the default forest ($HANDLOOP_FOREST, else the one ci/forest.sh trains into the
//     build tree); skipped with a message when there is none. Counter
//     `labelled_pixels`: the pixels the forest labels per frame, the default
//     votes_per_side lattice (tracker/quad_labels.h).
//   .../3particles/every_pixel_votes: the same with votes_per_side 0.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "sim/simulated_camera.h"
#include "tools/bench/bench_scenes.h"
#include "tracker/tracker.h"

namespace handloop::sim {
namespace {

const std::vector<cv::Mat>& CycleFrames() {
  static const std::vector<cv::Mat> frames = [] {
    SimulatedCamera camera(DefaultRig(), CameraIntrinsics(), LoadSensorProfile("senz3d").parameters,
                           /*seed=*/1);
    std::vector<cv::Mat> depth;
    int index = 0;
    for (const SceneState& scene : PoseCycle()) {
      CapturedFrame frame;
      camera.Capture(scene, index, index / 60.0, &frame);
      depth.push_back(frame.sensor.depth.clone());
      ++index;
    }
    return depth;
  }();
  return frames;
}

std::shared_ptr<const tracker::DecisionForest> DefaultForest() {
  const char* path = std::getenv("HANDLOOP_FOREST");
  const std::string file = path != nullptr && *path != '\0' ? path : HANDLOOP_BUILT_FOREST;
  if (!std::filesystem::is_regular_file(file)) return nullptr;
  return tracker::LoadDecisionForest(file);
}

void Track(benchmark::State& state, int particles, bool anatomical, int min_quad_size,
           bool late_fusion, bool every_pixel_votes) {
  const std::vector<cv::Mat>& frames = CycleFrames();
  tracker::TrackerConfig config;
  std::shared_ptr<const tracker::DecisionForest> forest;
  if (late_fusion) {
    forest = DefaultForest();
    if (!forest) {
      state.SkipWithError("no forest: set HANDLOOP_FOREST or run ci/forest.sh");
      return;
    }
  } else {
    config.detection.mode = tracker::TrackerMode::kDepthOnly;
  }
  config.particles.count = particles;
  config.optimizer.iterations = 10;
  config.threads = 1;
  if (anatomical) {
    config.weights = tracker::AnatomicalEnergy().weights;
    config.energy_options = tracker::AnatomicalEnergy().options;
  }
  config.depth.min_quad_size = min_quad_size;
  if (every_pixel_votes) config.detection.votes_per_side = 0;
  tracker::Tracker tracker(tracker::CameraIntrinsics(), config, forest);
  tracker.Track(frames[0], 0.0);
  size_t frame = 1;
  std::int64_t pairs = 0, quads = 0, lost = 0, tracked = 0, labelled = 0;
  double preprocess_ms = 0.0, optimization_ms = 0.0, labelling_ms = 0.0;
  for (auto _ : state) {
    const tracker::TrackResult result = tracker.Track(frames[frame], frame / 60.0);
    benchmark::DoNotOptimize(result.pose.data());
    pairs += result.counters.gaussian_pairs;
    quads += result.counters.quads;
    lost += result.status == tracker::TrackingStatus::kLost;
    preprocess_ms += result.timings.preprocess_ms;
    optimization_ms += result.timings.optimization_ms;
    labelling_ms += result.timings.labelling_ms;
    labelled += result.counters.labelled_pixels;
    ++tracked;
    frame = (frame + 1) % frames.size();
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(tracked), benchmark::Counter::kIsRate);
  state.counters["pairs"] = static_cast<double>(pairs) / static_cast<double>(tracked);
  state.counters["quads"] = static_cast<double>(quads) / static_cast<double>(tracked);
  state.counters["preprocess_us"] = 1e3 * preprocess_ms / static_cast<double>(tracked);
  state.counters["optimize_us"] = 1e3 * optimization_ms / static_cast<double>(tracked);
  if (late_fusion) {
    state.counters["label_us"] = 1e3 * labelling_ms / static_cast<double>(tracked);
    state.counters["labelled_pixels"] =
        static_cast<double>(labelled) / static_cast<double>(tracked);
  }
  state.counters["lost"] = static_cast<double>(lost) / static_cast<double>(tracked);
}

const bool kTrackBenchmarksRegistered = [] {
  const auto add = [](const char* name, int particles, bool anatomical, int min_quad_size,
                      bool late_fusion = false, bool every_pixel_votes = false) {
    benchmark::RegisterBenchmark(name, Track, particles, anatomical, min_quad_size, late_fusion,
                                 every_pixel_votes)
        ->Unit(benchmark::kMicrosecond);
  };
  add("BM_TrackDepthOnly/1particle", 1, false, 1);
  add("BM_TrackDepthOnly/2particles", 2, false, 1);
  add("BM_TrackDepthOnly/1particle/anatomical", 1, true, 1);
  add("BM_TrackDepthOnly/2particles/anatomical", 2, true, 1);
  add("BM_TrackDepthOnly/1particle/min_quad2", 1, false, 2);
  add("BM_TrackDepthOnly/2particles/min_quad2", 2, false, 2);
  add("BM_TrackLateFusion/2particles", 2, false, 1, true);
  add("BM_TrackLateFusion/3particles", 3, false, 1, true);
  add("BM_TrackLateFusion/3particles/every_pixel_votes", 3, false, 1, true, true);
  return true;
}();

}  // namespace
}  // namespace handloop::sim

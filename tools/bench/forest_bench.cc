// The decision forest's inference (tracker/decision_forest.h) on a realistic frame.
//
// Stable names:
//   BM_ForestInfer/320x240: one thread, DecisionForest::Classify of a 320x240 Senz3D
//     dataset item, a hand (the default shape, a dataset pose) with its palm 380-420 mm
//     away and nothing else in the working volume; counters fps and pixels (foreground
//     pixels classified a frame). The forest is the default one (ci/forest.sh):
//     $HANDLOOP_FOREST_MODEL, else BUILD/models/default.forest next to this binary's
//     BUILD/tools/; without one the benchmark is skipped with a message.
//   BM_ForestLabel/320x240: the same pixels one DecisionForest::Label call each (the
//     tracker's per-quad vote); counter fps.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "sim/dataset.h"
#include "tracker/decision_forest.h"

namespace handloop {
namespace {

namespace fs = std::filesystem;

std::string ModelPath() {
  if (const char* path = std::getenv("HANDLOOP_FOREST_MODEL")) return path;
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  return (exe.parent_path().parent_path() / "models" / "default.forest").string();
}

const std::optional<tracker::DecisionForest>& Forest() {
  static const std::optional<tracker::DecisionForest> forest =
      []() -> std::optional<tracker::DecisionForest> {
    std::ifstream in(ModelPath(), std::ios::binary);
    if (!in) return std::nullopt;
    std::stringstream bytes;
    bytes << in.rdbuf();
    return tracker::DecisionForest::Deserialize(bytes.str());
  }();
  return forest;
}

// The frame: the item with the most hand pixels in the working volume of the first 8.
const cv::Mat& Frame() {
  static const cv::Mat frame = [] {
    sim::DatasetConfig config = sim::DefaultDatasetConfig();
    config.shapes.resize(1);
    config.distance_min_mm = 380;
    config.distance_max_mm = 420;
    config.wall_probability = 0;
    config.sphere_probability = 0;
    const sim::DatasetGenerator generator(config);
    sim::DatasetGenerator::Worker worker = generator.MakeWorker();
    cv::Mat best;
    int most = -1;
    for (std::uint64_t index = 0; index < 8; ++index) {
      sim::DatasetItem item;
      worker.Make(index, &item);
      const int pixels = cv::countNonZero((item.depth >= 150) & (item.depth <= 600));
      if (pixels > most) most = pixels, best = item.depth.clone();
    }
    return best;
  }();
  return frame;
}

void ForestInfer(benchmark::State& state, bool per_pixel) {
  if (!Forest()) {
    state.SkipWithError(("no forest model at " + ModelPath() + " (run ci/forest.sh)").c_str());
    return;
  }
  const tracker::DecisionForest& forest = *Forest();
  const cv::Mat& depth = Frame();
  std::vector<cv::Point> pixels;
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const int z = depth.at<std::uint16_t>(y, x);
      if (z >= forest.config().min_depth_mm && z <= forest.config().max_depth_mm) {
        pixels.emplace_back(x, y);
      }
    }
  }
  std::vector<std::uint8_t> labels;
  for (auto _ : state) {
    if (per_pixel) {
      forest.Labels(depth, pixels, &labels);
      benchmark::DoNotOptimize(labels.data());
    } else {
      const cv::Mat classified = forest.Classify(depth);
      benchmark::DoNotOptimize(classified.data);
    }
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["pixels"] = static_cast<double>(pixels.size());
}

const bool kForestBenchmarksRegistered = [] {
  benchmark::RegisterBenchmark("BM_ForestInfer/320x240", ForestInfer, false)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ForestLabel/320x240", ForestInfer, true)
      ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
}  // namespace handloop

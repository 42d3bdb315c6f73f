// Dataset items (sim/dataset.h), the cost behind handloop dataset's items/s.
//
// Stable names:
//   BM_DatasetItem: DatasetGenerator::Worker::Make on the default config (one shape,
//     `senz3d`): sampling, skinning, rendering and the sensor model; counter items/s.
//   BM_DatasetItemPng: the same plus encoding the depth and label PNGs as the writer
//     does by default (sim/internal/png_writer.h, level 0).
#include <benchmark/benchmark.h>

#include "sim/dataset.h"
#include "sim/internal/png_writer.h"

namespace handloop::sim {
namespace {

const DatasetGenerator& Generator() {
  static const DatasetGenerator generator = [] {
    DatasetConfig config = DefaultDatasetConfig();
    config.shapes.resize(1);
    return DatasetGenerator(config);
  }();
  return generator;
}

void DatasetItemBench(benchmark::State& state, bool encode) {
  DatasetGenerator::Worker worker = Generator().MakeWorker();
  DatasetItem item;
  std::uint64_t index = 0;
  for (auto _ : state) {
    worker.Make(index++ % 1000, &item);
    if (encode) {
      benchmark::DoNotOptimize(internal::EncodeGreyPng(item.depth, 0).size());
      benchmark::DoNotOptimize(internal::EncodeGreyPng(item.labels, 0).size());
    }
    benchmark::DoNotOptimize(item.depth.data);
  }
  state.counters["items/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

const bool kRegistered = [] {
  benchmark::RegisterBenchmark("BM_DatasetItem", DatasetItemBench, false)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_DatasetItemPng", DatasetItemBench, true)
      ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
}  // namespace handloop::sim

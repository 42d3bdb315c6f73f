// Dataset items (sim/dataset.h), the cost behind handloop dataset's items/s.
//
// Stable names:
//   BM_DatasetItem: DatasetGenerator::Worker::Make on the default config (one shape,
//     `senz3d`): sampling, skinning, rendering and the sensor model; counter items/s.
//   BM_DatasetItemPng: the same plus encoding the depth and label PNGs as the writer
//     does by default (sim/internal/png_writer.h, level 0).
//   BM_DatasetChecksums: the manifest's XXH3 checksums of those two PNGs
//     (sim/internal/dataset_checksum.h), over 64 items' files; counter bytes/s.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "sim/dataset.h"
#include "sim/internal/dataset_checksum.h"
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
      benchmark::DoNotOptimize(internal::EncodePng(item.depth, 0).size());
      benchmark::DoNotOptimize(internal::EncodePng(item.labels, 0).size());
    }
    benchmark::DoNotOptimize(item.depth.data);
  }
  state.counters["items/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void DatasetChecksumsBench(benchmark::State& state) {
  DatasetGenerator::Worker worker = Generator().MakeWorker();
  DatasetItem item;
  std::vector<std::string> files;
  for (std::uint64_t index = 0; index < 64; ++index) {
    worker.Make(index, &item);
    files.push_back(internal::EncodePng(item.depth, 0));
    files.push_back(internal::EncodePng(item.labels, 0));
  }
  size_t next = 0, bytes = 0;
  for (auto _ : state) {
    for (int k = 0; k < 2; ++k, next = (next + 1) % files.size()) {
      benchmark::DoNotOptimize(internal::DatasetChecksum(files[next]));
      bytes += files[next].size();
    }
  }
  state.counters["items/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["bytes/s"] = benchmark::Counter(
      static_cast<double>(bytes), benchmark::Counter::kIsRate, benchmark::Counter::kIs1024);
}

const bool kDatasetBenchmarksRegistered = [] {
  benchmark::RegisterBenchmark("BM_DatasetItem", DatasetItemBench, false)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_DatasetItemPng", DatasetItemBench, true)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_DatasetChecksums", DatasetChecksumsBench)
      ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
}  // namespace handloop::sim

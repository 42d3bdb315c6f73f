// Writing a dataset to disk (handloop dataset; layout in sim/DATASET.md), in shards,
// resumable, never leaving a half-written item that looks complete.
//
// Every file of an item is written to a temporary name and renamed into place; only
// then is the item's line (its files and their XXH3 checksums) appended to the
// shard's manifest, manifest/shard-K-of-N.jsonl, in one write. An item counts as made
// when, and only when, its manifest line is there: a run killed at any point and
// started again redoes exactly the items without one (a torn last line is dropped).
// Finalizing joins the shards' manifests into manifest.jsonl and annotations.jsonl
// (item order), checking that every item 0..count-1 is there once with its files.
#ifndef HANDLOOP_SIM_DATASET_WRITER_H_
#define HANDLOOP_SIM_DATASET_WRITER_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "sim/dataset.h"

namespace handloop::sim {

struct DatasetJob {
  std::filesystem::path out;
  std::uint64_t count = 0;  // items in the whole dataset
  int shard_index = 1;      // this job makes items i with i % shard_count == shard_index - 1
  int shard_count = 1;
  int threads = 1;
  // zlib level of the PNGs: 0 stores them (fast: the default), 1-9 compress them about
  // 3x at several ms per item (sim/internal/png_writer.h).
  int png_compression = 0;
  // Extra per-item output (the CLI's --pcd): called with the item and the path it
  // must write, from worker threads; it must write exactly that file.
  std::function<void(const DatasetItem&, const std::filesystem::path&)> write_extra;
  std::string extra_folder;     // e.g. "pcd"
  std::string extra_extension;  // e.g. ".pcd"
  // Called after each item, from one thread at a time: items made so far by this
  // job, and how many it has to make (the shard's items not in its manifest yet).
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;
};

struct DatasetJobResult {
  std::uint64_t shard_items = 0;  // items of this shard
  std::uint64_t found = 0;        // already in the manifest (a resumed run)
  std::uint64_t made = 0;
  double seconds = 0.0;
};

// Makes this shard's items that the manifest does not list yet. The directory holds
// config.yaml: created by the first job, and any later job (another shard, a resumed
// run) must have the same config text and count, or InputError says so. Throws
// InputError for files it cannot write.
DatasetJobResult RunDatasetJob(const DatasetGenerator& generator, const DatasetJob& job);

struct DatasetSummary {
  std::uint64_t items = 0;
  std::string checksum;  // over every item's files in item order: equal datasets, equal sums
};

// Joins the shards' manifests of dir (any shard counts, e.g. a single run's 1-of-1)
// into dir/manifest.jsonl and dir/annotations.jsonl, atomically. Throws InputError
// naming the missing or duplicated items, or a file whose checksum does not match
// (with verify_files, every file is read back and checked).
DatasetSummary FinalizeDataset(const std::filesystem::path& dir, bool verify_files);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_DATASET_WRITER_H_

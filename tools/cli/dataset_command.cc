// handloop dataset: labelled synthetic depth at scale (sim/dataset.h,
// sim/dataset_writer.h; the format in sim/DATASET.md).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <mutex>

#include "sim/dataset.h"
#include "sim/dataset_writer.h"
#include "sim/input_error.h"
#include "tools/cli/commands.h"
#include "tools/cli/dataset_pcd.h"

namespace handloop::cli {
namespace {

// A progress bar on a terminal (items/s, ETA), redrawn at most 10 times a second.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled), start_(Clock::now()) {}
  void Update(std::uint64_t done, std::uint64_t total) {
    if (!enabled_) return;
    const Clock::time_point now = Clock::now();
    if (done != total && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double seconds = std::chrono::duration<double>(now - start_).count();
    const double rate = seconds > 0.0 ? done / seconds : 0.0;
    const double eta = rate > 0.0 ? (total - done) / rate : 0.0;
    constexpr int kWidth = 30;
    const int filled = total > 0 ? static_cast<int>(kWidth * done / total) : kWidth;
    std::fprintf(stderr, "\r[%s%s] %llu/%llu items  %.0f items/s  ETA %.0f s ",
                 std::string(filled, '#').c_str(), std::string(kWidth - filled, ' ').c_str(),
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total),
                 rate, eta);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_;
  Clock::time_point start_, last_;
};

}  // namespace

Command AddDatasetCommand(CLI::App& parent) {
  struct Options {
    std::string config;
    std::uint64_t count = 0;
    std::string out;
    std::string shard;
    int threads = 2;
    bool pcd = false;
    bool finalize_only = false;
    bool verify = false;
    int png_compression = 0;
  };
  auto options = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "dataset",
      "Generate labelled synthetic depth: per item a 16-bit depth PNG, an 8-bit part-label PNG "
      "and annotations (sim/DATASET.md). Item i is a pure function of (config, seed, i): "
      "shards anywhere make the items one run makes. Resumes an interrupted run; an unsharded "
      "run, or --finalize after all shards, writes manifest.jsonl and annotations.jsonl");
  app->add_option("--config", options->config, "Dataset config (YAML; default: the built-in)");
  app->add_option("--count", options->count, "Items in the whole dataset")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 40));
  app->add_option("--out", options->out, "Dataset directory")->required();
  app->add_option("--shard", options->shard, "K/N: make items i with i % N == K - 1");
  app->add_option("--threads", options->threads, "Worker threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app->add_option("--png-compression", options->png_compression,
                  "zlib level of the PNGs: 0 stores them (fastest, about 230 KB per item), 1-9 "
                  "compress about 3x at several ms per item")
      ->capture_default_str()
      ->check(CLI::Range(0, 9));
  app->add_flag("--pcd", options->pcd, "Also write an organized PCL PointXYZL cloud per item");
  app->add_flag("--finalize", options->finalize_only,
                "Only join the shards' manifests (every shard done) into manifest.jsonl");
  app->add_flag("--verify", options->verify, "When finalizing, read back every file's checksum");
  return {
      app, [options] {
        if (options->finalize_only) {
          const sim::DatasetSummary summary = sim::FinalizeDataset(options->out, options->verify);
          std::cout << "dataset: " << summary.items << " items in " << options->out << ", checksum "
                    << summary.checksum << "\n";
          return kExitOk;
        }
        if (options->count == 0) throw sim::InputError("--count N is required");
        sim::DatasetJob job;
        job.out = options->out;
        job.count = options->count;
        job.threads = options->threads;
        if (!options->shard.empty()) {
          const size_t slash = options->shard.find('/');
          try {
            if (slash == std::string::npos) throw std::invalid_argument("no /");
            size_t used = 0;
            job.shard_index = std::stoi(options->shard.substr(0, slash), &used);
            if (used != slash) throw std::invalid_argument("K");
            job.shard_count = std::stoi(options->shard.substr(slash + 1), &used);
            if (used != options->shard.size() - slash - 1) throw std::invalid_argument("N");
          } catch (const std::exception&) {
            throw sim::InputError("--shard " + options->shard + ": not K/N (e.g. 1/4)");
          }
        }
        const sim::DatasetConfig config = options->config.empty()
                                              ? sim::DefaultDatasetConfig()
                                              : sim::LoadDatasetConfig(options->config);
        if (options->pcd) {
          job.write_extra = WritePointCloud(config.intrinsics);
          job.extra_folder = "pcd";
          job.extra_extension = ".pcd";
        }
        const sim::DatasetGenerator generator(config);
        ProgressBar bar(isatty(STDERR_FILENO) != 0);
        job.progress = [&bar](std::uint64_t done, std::uint64_t total) { bar.Update(done, total); };
        const sim::DatasetJobResult result = sim::RunDatasetJob(generator, job);
        std::printf(
            "dataset: shard %d/%d: %llu items, %llu made, %llu already there; "
            "%.1f s, %.0f items/s\n",
            job.shard_index, job.shard_count, static_cast<unsigned long long>(result.shard_items),
            static_cast<unsigned long long>(result.made),
            static_cast<unsigned long long>(result.found), result.seconds,
            result.seconds > 0 ? result.made / result.seconds : 0.0);
        if (job.shard_count == 1) {
          const sim::DatasetSummary summary = sim::FinalizeDataset(options->out, false);
          std::printf("dataset: %llu items in %s, checksum %s\n",
                      static_cast<unsigned long long>(summary.items), options->out.c_str(),
                      summary.checksum.c_str());
        }
        return kExitOk;
      }};
}

}  // namespace handloop::cli

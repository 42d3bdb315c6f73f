// handloop train-forest, merge-forest, eval-forest: the decision forest
// (tracker/decision_forest.h) trained on a finalized dataset (sim/DATASET.md), one tree
// per job if wanted, merged, and evaluated per pixel.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "sim/input_error.h"
#include "sim/png_files.h"
#include "sim/preview.h"
#include "tools/cli/commands.h"
#include "tools/cli/hand_places.h"
#include "tools/cli/parallel_runs.h"
#include "tools/cli/text_files.h"
#include "tracker/decision_forest.h"

namespace handloop::cli {
namespace {

namespace fs = std::filesystem;

// The dataset's items in order (manifest.jsonl), at most `limit` (0: all).
std::vector<tracker::ForestImage> LoadItems(const fs::path& dir, int limit) {
  const fs::path manifest = dir / "manifest.jsonl";
  if (!fs::is_regular_file(manifest)) {
    throw sim::InputError("--data '" + dir.string() +
                          "': no manifest.jsonl (not a finalized dataset: handloop dataset "
                          "--finalize)");
  }
  std::vector<tracker::ForestImage> items;
  std::ifstream in(manifest);
  std::string line;
  while (std::getline(in, line) && (limit == 0 || static_cast<int>(items.size()) < limit)) {
    nlohmann::json record;
    try {
      record = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& error) {
      throw sim::InputError(manifest.string() + ": not JSON: " + error.what());
    }
    tracker::ForestImage item;
    for (const char* key : {"depth", "labels"}) {
      const fs::path file = dir / record.at(key).at("path").get<std::string>();
      cv::Mat image = sim::ReadGreyPng(file);
      const int type = std::string(key) == "depth" ? CV_16UC1 : CV_8UC1;
      if (image.type() != type) {
        throw sim::InputError(file.string() + ": " +
                              (type == CV_16UC1 ? "not 16-bit depth" : "not 8-bit labels"));
      }
      (std::string(key) == "depth" ? item.depth : item.labels) = image;
    }
    items.push_back(std::move(item));
  }
  if (items.empty()) throw sim::InputError(manifest.string() + ": no items");
  return items;
}

tracker::DecisionForest ReadForest(const fs::path& file) {
  try {
    return tracker::DecisionForest::Deserialize(ReadTextFile(file));
  } catch (const std::invalid_argument& error) {
    throw sim::InputError(file.string() + ": " + error.what());
  }
}

void WriteForest(const tracker::DecisionForest& forest, const fs::path& file) {
  std::error_code ignored;
  if (file.has_parent_path()) fs::create_directories(file.parent_path(), ignored);
  WriteTextFileAtomically(file, forest.Serialize());
}

// Over the foreground pixels (depth in the working volume): confusion[truth][predicted],
// and the hand pixels and the right ones by place.
struct EvalCounts {
  std::vector<std::vector<long>> confusion = std::vector<std::vector<long>>(
      tracker::kForestLabels, std::vector<long>(tracker::kForestLabels, 0));
  struct Place {
    long pixels = 0, right = 0;
  };
  Place by_place[kHandPlaces];
};

EvalCounts Count(const tracker::DecisionForest& forest,
                 const std::vector<tracker::ForestImage>& items,
                 const std::vector<cv::Mat>& predicted) {
  EvalCounts counts;
  for (size_t i = 0; i < items.size(); ++i) {
    for (int y = 0; y < predicted[i].rows; ++y) {
      for (int x = 0; x < predicted[i].cols; ++x) {
        const int z = items[i].depth.at<std::uint16_t>(y, x);
        if (z < forest.config().min_depth_mm || z > forest.config().max_depth_mm) continue;
        const int truth = items[i].labels.at<std::uint8_t>(y, x);
        const int guess = predicted[i].at<std::uint8_t>(y, x);
        ++counts.confusion[truth][guess];
        if (truth == 0) continue;
        EvalCounts::Place& place =
            counts.by_place[static_cast<int>(PlaceOf(items[i].labels, x, y))];
        ++place.pixels;
        place.right += truth == guess ? 1 : 0;
      }
    }
  }
  return counts;
}

void PrintCounts(const EvalCounts& counts, size_t images,
                 const tracker::ForestTrainingConfig& config) {
  const auto& confusion = counts.confusion;
  long hand = 0, hand_right = 0, all = 0, all_right = 0;
  for (int truth = 0; truth < tracker::kForestLabels; ++truth) {
    for (int guess = 0; guess < tracker::kForestLabels; ++guess) {
      const long count = confusion[truth][guess];
      all += count;
      all_right += truth == guess ? count : 0;
      hand += truth > 0 ? count : 0;
      hand_right += truth > 0 && truth == guess ? count : 0;
    }
  }
  const auto percent = [](long part, long whole) { return whole > 0 ? 100.0 * part / whole : 0.0; };
  std::printf(
      "eval-forest: %zu images, %ld foreground pixels (depth %.0f-%.0f mm), %ld of them hand "
      "(truth 1-12)\n",
      images, all, config.min_depth_mm, config.max_depth_mm, hand);
  std::printf("eval-forest: hand-part accuracy (truth 1-12) %.2f%%\n", percent(hand_right, hand));
  const char* const place_names[kHandPlaces] = {"inside a part", "at a part border",
                                                "on the hand's outline"};
  std::printf("eval-forest: hand-part accuracy by where the pixel lies in the truth:");
  for (int place = 0; place < kHandPlaces; ++place) {
    std::printf("%s %s %.2f%% (%ld pixels)", place == 0 ? "" : ",", place_names[place],
                percent(counts.by_place[place].right, counts.by_place[place].pixels),
                counts.by_place[place].pixels);
  }
  std::printf("\n");
  std::printf("eval-forest: foreground accuracy (truth 0-12) %.2f%%\n", percent(all_right, all));
  std::printf(
      "confusion (rows: truth 0-12, columns: predicted 0-12), %% of the row; (pixels in the "
      "row):\n    |");
  for (int guess = 0; guess < tracker::kForestLabels; ++guess) std::printf(" %5d", guess);
  std::printf("\n");
  for (int truth = 0; truth < tracker::kForestLabels; ++truth) {
    long row = 0;
    for (long count : confusion[truth]) row += count;
    std::printf("%3d |", truth);
    for (long count : confusion[truth]) std::printf(" %5.1f", percent(count, row));
    std::printf("  (%ld)\n", row);
  }
}

}  // namespace

Command AddTrainForestCommand(CLI::App& parent) {
  struct Options {
    std::string data, out, first_stage;
    int tree = -1;
    int trees = 3;
    int context_trees = 0;
    float context_share = 0.0f;
    int images = 0;
    tracker::ForestTrainingConfig config;
  };
  auto options = std::make_shared<Options>();
  options->config.threads = 2;
  CLI::App* app = parent.add_subcommand(
      "train-forest",
      "Train the part-label decision forest on a finalized dataset (handloop dataset): every "
      "tree, or with --tree K only tree K, as its own job (join with merge-forest). Trees are "
      "bitwise the same whatever --threads");
  app->add_option("--data", options->data, "Dataset directory")->required();
  app->add_option("--out", options->out, "Model file to write")->required();
  app->add_option("--tree", options->tree, "Train only this tree (0-based)")
      ->check(CLI::Range(0, 1000));
  app->add_option("--trees", options->trees, "Trees of the forest")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app->add_option("--context-trees", options->context_trees,
                  "Second-stage trees (auto-context), trained after the --trees first-stage "
                  "trees on their labels; the forest's output is theirs")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  app->add_option("--context-fraction", options->config.context_fraction,
                  "Share of a second-stage tree's candidates that read the first stage's labels")
      ->capture_default_str()
      ->check(CLI::Range(0.0f, 1.0f));
  app->add_option("--first-stage", options->first_stage,
                  "With --context-trees: take the first stage from this model (its first-stage "
                  "trees) instead of training it; the settings given here train the second")
      ->check(CLI::ExistingFile);
  app->add_option(
         "--context-share", options->context_share,
         "With --context-trees: the share of the items, the last ones, that train the "
         "second stage only (on first-stage labels of images the first stage never saw); 0: "
         "both stages on every item")
      ->capture_default_str()
      ->check(CLI::Range(0.0f, 0.95f));
  app->add_option("--images", options->images, "Use the first N items (default all)")
      ->check(CLI::Range(1, 100000000));
  app->add_option("--max-depth", options->config.max_depth)
      ->capture_default_str()
      ->check(CLI::Range(1, 40));
  app->add_option("--pixels-per-image", options->config.pixels_per_image)
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  app->add_option("--offsets-per-node", options->config.offsets_per_node)
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  app->add_option("--thresholds-per-offset", options->config.thresholds_per_offset)
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app->add_option("--min-samples-per-leaf", options->config.min_samples_per_leaf)
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app->add_option("--max-offset", options->config.max_offset, "Offset range, pixel-mm per axis")
      ->capture_default_str()
      ->check(CLI::Range(1.0f, 1e6f));
  app->add_option("--hand-fraction", options->config.hand_fraction,
                  "Share of each image's pixels drawn from its hand pixels (label != 0)")
      ->capture_default_str()
      ->check(CLI::Range(0.0f, 1.0f));
  app->add_option("--part-balance", options->config.part_balance,
                  "Share of the hand pixels drawn part-balanced: a part of the image, then a pixel")
      ->capture_default_str()
      ->check(CLI::Range(0.0f, 1.0f));
  app->add_option("--offset-power", options->config.offset_power,
                  "Offsets per axis max-offset * U^power: 1 uniform, > 1 more short ones")
      ->capture_default_str()
      ->check(CLI::Range(0.25f, 8.0f));
  app->add_option("--hole-mm", options->config.hole_mm,
                  "What a probe on a pixel without a measurement reads (10000: background)")
      ->capture_default_str()
      ->check(CLI::Range(0.0f, 10000.0f));
  app->add_option("--far-clamp-mm", options->config.far_clamp_mm,
                  "A probe deeper than the pixel + this reads the pixel + this (0: no clamp)")
      ->capture_default_str()
      ->check(CLI::Range(0.0f, 10000.0f));
  app->add_option("--unary-fraction", options->config.unary_fraction,
                  "Share of candidates comparing one probe with the pixel's own depth")
      ->capture_default_str()
      ->check(CLI::Range(0.0f, 1.0f));
  app->add_option("--seed", options->config.seed)->capture_default_str();
  app->add_option("--threads", options->config.threads)
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  return {app, [options] {
            if (options->tree >= 0 && options->context_trees > 0) {
              throw sim::InputError(
                  "--tree with --context-trees: a second stage trains in one job, after its "
                  "first stage");
            }
            // A given first stage is checked before the items load (they can be GBs).
            std::optional<tracker::DecisionForest> given;
            if (!options->first_stage.empty()) {
              if (options->context_trees == 0) {
                throw sim::InputError("--first-stage needs --context-trees");
              }
              given = ReadForest(options->first_stage).FirstStage();
              // What inference reads of the config must agree; the training settings
              // (depth, pixels, candidates) may differ between the stages.
              const tracker::ForestTrainingConfig& theirs = given->config();
              const tracker::ForestTrainingConfig& ours = options->config;
              if (theirs.min_depth_mm != ours.min_depth_mm ||
                  theirs.max_depth_mm != ours.max_depth_mm || theirs.hole_mm != ours.hole_mm ||
                  theirs.far_clamp_mm != ours.far_clamp_mm) {
                throw sim::InputError(options->first_stage +
                                      ": its first stage reads depth with another working "
                                      "volume, hole value or far clamp than this command");
              }
            }
            std::vector<tracker::ForestImage> items = LoadItems(options->data, options->images);
            const size_t loaded = items.size();
            // With --context-share S the last S of the items train the second stage only,
            // on first-stage labels of images the first stage never saw; else (S = 0)
            // both stages train on every item.
            const size_t first_stage_items =
                options->context_trees > 0
                    ? std::max<size_t>(1, static_cast<size_t>(std::llround(
                                              items.size() * (1.0 - options->context_share))))
                    : items.size();
            std::vector<tracker::ForestImage> second_items(items.begin() + first_stage_items,
                                                           items.end());
            if (options->context_trees > 0 && second_items.empty()) second_items = items;
            items.resize(first_stage_items);
            const auto start = std::chrono::steady_clock::now();
            tracker::DecisionForest forest(options->config);
            const int first = options->tree >= 0 ? options->tree : 0;
            const int last = options->tree >= 0 ? options->tree + 1 : options->trees;
            const auto train = [&](int tree, int stage) {
              forest.AddTree(tracker::DecisionForest::TrainTree(stage == 0 ? items : second_items,
                                                                options->config, tree, stage));
              std::printf("train-forest: tree %d (stage %d): %zu nodes, %zu leaves\n", tree, stage,
                          forest.trees().back().nodes.size(), forest.trees().back().leaves.size());
              std::fflush(stdout);  // progress in a log file too
            };
            if (given) {
              for (const tracker::DecisionTree& tree : given->trees()) forest.AddTree(tree);
            } else {
              for (int tree = first; tree < last; ++tree) train(tree, 0);
            }
            if (options->context_trees > 0) {
              // The first stage's labels of every training image, as inference makes them.
              RunInParallel(second_items.size(), options->config.threads, [&](size_t i) {
                second_items[i].first_stage = forest.Classify(second_items[i].depth);
              });
              const int first_context = static_cast<int>(forest.trees().size());
              for (int k = 0; k < options->context_trees; ++k) train(first_context + k, 1);
            }
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const int trained =
                (options->first_stage.empty() ? last - first : 0) + options->context_trees;
            WriteForest(forest, options->out);
            std::printf(
                "train-forest: %d tree(s) on %zu images in %.1f s into %s (%zu bytes; %zu bytes "
                "in memory)\n",
                trained, loaded, seconds, options->out.c_str(), forest.Serialize().size(),
                forest.MemoryBytes());
            return kExitOk;
          }};
}

Command AddMergeForestCommand(CLI::App& parent) {
  struct Options {
    std::vector<std::string> models;
    std::string out;
  };
  auto options = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "merge-forest",
      "Join model files of single trees (train-forest --tree K) into one forest, in tree "
      "order; refuses other training configs and a tree twice");
  app->add_option("models", options->models, "Model files")->required();
  app->add_option("--out", options->out, "Model file to write")->required();
  return {
      app, [options] {
        std::map<int, tracker::DecisionTree> trees;
        std::optional<tracker::DecisionForest> first;
        for (const std::string& file : options->models) {
          tracker::DecisionForest forest = ReadForest(file);
          if (!first) {
            first = tracker::DecisionForest(forest.config());
          } else if (tracker::DecisionForest(forest.config()).Serialize() != first->Serialize()) {
            throw sim::InputError(file + ": trained with another config than " +
                                  options->models.front());
          }
          for (const tracker::DecisionTree& tree : forest.trees()) {
            if (!trees.emplace(tree.index, tree).second) {
              throw sim::InputError(file + ": tree " + std::to_string(tree.index) +
                                    " is in more than one input");
            }
          }
        }
        for (auto& [index, tree] : trees) first->AddTree(std::move(tree));
        WriteForest(*first, options->out);
        std::printf("merge-forest: %zu trees into %s\n", first->trees().size(),
                    options->out.c_str());
        return kExitOk;
      }};
}

Command AddEvalForestCommand(CLI::App& parent) {
  struct Options {
    std::string model, data, overlays;
    int images = 0;
    int threads = 2;
    bool first_stage = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "eval-forest",
      "Per-pixel accuracy of a forest on a dataset: over hand pixels (truth 1-12) and over "
      "all foreground pixels (depth in the working volume, truth 0-12), and the confusion "
      "matrix; label overlays of the first items with --overlays DIR");
  app->add_option("--model", options->model, "Model file")->required();
  app->add_option("--data", options->data, "Finalized dataset directory")->required();
  app->add_option("--images", options->images, "Use the first N items (default all)")
      ->check(CLI::Range(1, 100000000));
  app->add_option("--threads", options->threads, "Items classified at once")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app->add_option("--overlays", options->overlays, "Write label-overlay PNGs of 4 items here");
  app->add_flag("--first-stage", options->first_stage,
                "Evaluate the model's first-stage trees alone (what its second stage reads)");
  return {
      app, [options] {
        const tracker::DecisionForest model = ReadForest(options->model);
        const tracker::DecisionForest forest = options->first_stage ? model.FirstStage() : model;
        const std::vector<tracker::ForestImage> items = LoadItems(options->data, options->images);
        std::vector<cv::Mat> predicted(items.size());
        RunInParallel(items.size(), options->threads,
                      [&](size_t i) { predicted[i] = forest.Classify(items[i].depth); });
        PrintCounts(Count(forest, items, predicted), items.size(), forest.config());
        for (size_t i = 0; i < items.size() && !options->overlays.empty() && i < 4; ++i) {
          fs::create_directories(options->overlays);
          cv::Mat colours, truth_colours, both;
          cv::applyColorMap(predicted[i] * 20, colours, cv::COLORMAP_JET);
          colours.setTo(0, predicted[i] == 0);
          cv::applyColorMap(items[i].labels * 20, truth_colours, cv::COLORMAP_JET);
          truth_colours.setTo(0, items[i].labels == 0);
          cv::hconcat(truth_colours, colours, both);
          char name[64];
          std::snprintf(name, sizeof name, "overlay_%02zu.png", i);
          WriteTextFileAtomically(fs::path(options->overlays) / name, sim::EncodePng(both));
        }
        return kExitOk;
      }};
}

}  // namespace handloop::cli

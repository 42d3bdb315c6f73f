// Training of one tree of the decision forest (decision_forest.h): bagging, candidate
// splits and information gain, level by level, with the candidates of a level's nodes
// shared out among threads. Every draw is a hash of (seed, tree, node, candidate) and
// every choice has a fixed tie rule, so the tree is the same whatever the threads.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "tracker/decision_forest.h"
#include "tracker/internal/forest_feature.h"
#include "tracker/internal/splitmix.h"

namespace handloop::tracker {
namespace {

using internal::DepthView;
using internal::LabelView;

// What a tree reads of its training images: the depth and, for a second-stage tree,
// the first stage's labels.
struct TrainingViews {
  std::vector<DepthView> depth;
  std::vector<LabelView> first_stage;  // empty for a first-stage tree
};

// A pure function of its keys: training draws depend on nothing else.
std::uint64_t Hash(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  return internal::SplitMix64(
      internal::SplitMix64(internal::SplitMix64(internal::SplitMix64(seed) ^ a) ^ b) ^ c);
}

float Uniform(std::uint64_t bits) { return static_cast<float>((bits >> 40) * (1.0 / (1 << 24))); }

struct Sample {
  std::int32_t image;
  std::int16_t x, y;
  float inverse;  // 1 / depth
  std::uint8_t label;
  std::uint16_t depth;  // mm, in the working volume
};
static_assert(sizeof(Sample) == 16, "the depth fits in the padding");

double Entropy(const std::array<double, kForestLabels>& histogram, double total) {
  if (total <= 0) return 0.0;
  double entropy = 0.0;
  for (double count : histogram) {
    if (count > 0) entropy -= count / total * std::log2(count / total);
  }
  return entropy;
}

struct Split {
  double gain = 0.0;
  int candidate = -1;  // offset index; ties go to the lower index, then threshold
  float u[2] = {0, 0}, v[2] = {0, 0};
  int part = 0;  // ForestNode::part
  float threshold = 0;
};

// The response of sample s to the feature (u, v, part) (ForestNode::part).
float Response(const TrainingViews& views, const Sample& s, const float u[2], const float v[2],
               int part) {
  if (part == 0) return views.depth[s.image].Feature(s.x, s.y, s.depth, s.inverse, u, v);
  return internal::ContextFeature(s.x, s.y, s.inverse, u, v, part, views.first_stage[s.image]);
}

// One offset coordinate: uniform in +-max_offset for power 1 (the draws of format 2),
// else sign * max_offset * U^power, denser near 0 where the fingers' scale is.
float Offset(const ForestTrainingConfig& config, std::uint64_t bits) {
  const float t = 2 * Uniform(bits) - 1;
  if (config.offset_power == 1.0f) return t * config.max_offset;
  return std::copysign(std::pow(std::abs(t), config.offset_power), t) * config.max_offset;
}

// Candidate c of a node: offsets u, v; v = 0 (f = D(x + u / d) - d) for a share
// unary_fraction of the candidates; for a second-stage tree a share context_fraction
// reads the first stage's labels as the indicator of a part drawn from 1-12.
void Candidate(const ForestTrainingConfig& config, std::uint64_t key, int c, bool second_stage,
               float u[2], float v[2], int* part) {
  *part = second_stage && Uniform(Hash(key, c, 4, 0)) < config.context_fraction
              ? 1 + static_cast<int>(Hash(key, c, 5, 0) % (kForestLabels - 1))
              : 0;
  const bool unary = Uniform(Hash(key, c, 3, 0)) < config.unary_fraction;
  for (int axis = 0; axis < 2; ++axis) {
    u[axis] = Offset(config, Hash(key, c, 0, axis));
    v[axis] = unary ? 0.0f : Offset(config, Hash(key, c, 1, axis));
  }
}

// The best split among candidate offsets [first, last) of a node's samples.
Split BestSplit(const TrainingViews& views, const Sample* samples, size_t count,
                const ForestTrainingConfig& config, std::uint64_t key, int first, int last) {
  std::array<double, kForestLabels> parent{};
  for (size_t i = 0; i < count; ++i) parent[samples[i].label] += 1;
  const double parent_entropy = Entropy(parent, static_cast<double>(count));
  const int thresholds = config.thresholds_per_offset;
  std::vector<float> features(count);
  std::vector<float> cuts(thresholds);
  std::vector<std::array<double, kForestLabels>> bins(thresholds + 1);
  Split best;
  for (int c = first; c < last; ++c) {
    float u[2], v[2];
    int part;
    Candidate(config, key, c, !views.first_stage.empty(), u, v, &part);
    for (size_t i = 0; i < count; ++i) features[i] = Response(views, samples[i], u, v, part);
    for (int t = 0; t < thresholds; ++t) cuts[t] = features[Hash(key, c, 2, t) % count];
    std::sort(cuts.begin(), cuts.end());
    for (auto& bin : bins) bin.fill(0.0);
    for (size_t i = 0; i < count; ++i) {
      // Bin b: cuts[b - 1] <= f < cuts[b] (b = the cuts <= f, counted without branches);
      // left of threshold t are the bins <= t.
      int b = 0;
      for (int t = 0; t < thresholds; ++t) b += cuts[t] <= features[i] ? 1 : 0;
      bins[b][samples[i].label] += 1;
    }
    std::array<double, kForestLabels> left{};
    double left_count = 0;
    for (int t = 0; t < thresholds; ++t) {
      for (int l = 0; l < kForestLabels; ++l) left[l] += bins[t][l], left_count += bins[t][l];
      const double right_count = count - left_count;
      if (left_count < config.min_samples_per_leaf || right_count < config.min_samples_per_leaf) {
        continue;
      }
      std::array<double, kForestLabels> right;
      for (int l = 0; l < kForestLabels; ++l) right[l] = parent[l] - left[l];
      const double gain = parent_entropy - (left_count * Entropy(left, left_count) +
                                            right_count * Entropy(right, right_count)) /
                                               count;
      if (gain > best.gain) {
        best.gain = gain;
        best.candidate = c;
        std::copy(u, u + 2, best.u);
        std::copy(v, v + 2, best.v);
        best.part = part;
        best.threshold = cuts[t];
      }
    }
  }
  return best;
}

// Runs job(i) for i in [0, count) on `threads` threads (the caller's one of them).
template <typename Job>
void ParallelFor(int threads, size_t count, const Job& job) {
  std::atomic<size_t> next{0};
  const auto worker = [&] {
    for (size_t i = next++; i < count; i = next++) job(i);
  };
  std::vector<std::thread> pool;
  for (size_t t = 1; t < std::min<size_t>(threads, count); ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool) thread.join();
}

// The bag of tree `tree_key`: images drawn with replacement, pixels_per_image
// foreground pixels of each (a share hand_fraction of them drawn from its hand pixels,
// label != 0), ordered by image (locality while training).
std::vector<Sample> Bag(const std::vector<ForestImage>& images, const std::vector<DepthView>& views,
                        const ForestTrainingConfig& config, std::uint64_t tree_key) {
  std::vector<std::pair<int, size_t>> draws;  // (image, draw)
  for (size_t b = 0; b < images.size(); ++b) {
    draws.emplace_back(static_cast<int>(Hash(tree_key, 1, b, 0) % images.size()), b);
  }
  std::sort(draws.begin(), draws.end());
  std::vector<Sample> samples;
  std::vector<std::pair<std::int16_t, std::int16_t>> foreground, hand;
  std::array<std::vector<std::pair<std::int16_t, std::int16_t>>, kForestLabels> parts;
  std::vector<int> present;  // the parts with pixels in the image, ascending
  int cached = -1;
  for (const auto& [image, b] : draws) {
    const DepthView& view = views[image];
    const cv::Mat& labels = images[image].labels;
    if (image != cached) {
      foreground.clear();
      hand.clear();
      for (auto& part : parts) part.clear();
      for (int y = 0; y < view.rows; ++y) {
        for (int x = 0; x < view.cols; ++x) {
          if (!view.Foreground(x, y)) continue;
          foreground.emplace_back(x, y);
          const int label = labels.at<std::uint8_t>(y, x);
          if (label != 0) hand.emplace_back(x, y);
          if (label != 0 && label < kForestLabels) parts[label].emplace_back(x, y);
        }
      }
      present.clear();
      for (int l = 1; l < kForestLabels; ++l) {
        if (!parts[l].empty()) present.push_back(l);
      }
      cached = image;
    }
    if (foreground.empty()) continue;
    for (int j = 0; j < config.pixels_per_image; ++j) {
      const bool from_hand =
          !hand.empty() && Uniform(Hash(tree_key, 4, b, j)) < config.hand_fraction;
      // Part-balanced: the thin fingers get as many samples as the palm.
      const bool balanced = from_hand && !present.empty() && config.part_balance > 0 &&
                            Uniform(Hash(tree_key, 5, b, j)) < config.part_balance;
      const auto& pool = balanced ? parts[present[Hash(tree_key, 6, b, j) % present.size()]]
                                  : (from_hand ? hand : foreground);
      const auto [x, y] = pool[Hash(tree_key, 2, b, j) % pool.size()];
      const float depth = view.At(x, y);
      samples.push_back({image, x, y, 1.0f / depth, labels.at<std::uint8_t>(y, x),
                         static_cast<std::uint16_t>(depth)});
    }
  }
  return samples;
}

}  // namespace

DecisionTree DecisionForest::TrainTree(const std::vector<ForestImage>& images,
                                       const ForestTrainingConfig& config, int tree_index,
                                       int stage) {
  if (images.empty()) throw std::invalid_argument("TrainTree: no training images");
  if (stage != 0 && stage != 1) throw std::invalid_argument("TrainTree: stage is 0 or 1");
  TrainingViews views;
  for (const ForestImage& image : images) {
    if (image.depth.type() != CV_16UC1 || image.labels.type() != CV_8UC1 ||
        image.depth.size() != image.labels.size()) {
      throw std::invalid_argument("TrainTree: an image is not CV_16UC1 depth + CV_8UC1 labels");
    }
    views.depth.emplace_back(image.depth, config.min_depth_mm, config.max_depth_mm,
                             kForestBackgroundMm, config.hole_mm, config.far_clamp_mm);
    if (stage == 1) {
      if (image.first_stage.type() != CV_8UC1 || image.first_stage.size() != image.depth.size()) {
        throw std::invalid_argument(
            "TrainTree: a second-stage tree needs each image's first-stage labels (CV_8UC1, "
            "the depth's size)");
      }
      views.first_stage.emplace_back(image.first_stage);
    }
  }
  const std::uint64_t tree_key = Hash(config.seed, 0x74726565 /* "tree" */, tree_index, stage);
  std::vector<Sample> samples = Bag(images, views.depth, config, tree_key);
  DecisionTree tree;
  tree.index = tree_index;
  tree.stage = stage;
  tree.nodes.emplace_back();
  struct Work {
    int node;
    size_t begin, end;
  };
  // A task: candidates [first, last) of frontier node `work`.
  struct Task {
    size_t work;
    int first, last;
  };
  const int threads = std::max(1, config.threads);
  // About this many feature evaluations a task, so small nodes do not cost a task each
  // and large ones are shared.
  constexpr double kTaskEvaluations = 2e6;
  std::vector<Work> frontier = {{0, 0, samples.size()}};
  for (int depth = 0; !frontier.empty(); ++depth) {
    std::vector<Task> tasks;
    for (size_t w = 0; w < frontier.size(); ++w) {
      const size_t count = frontier[w].end - frontier[w].begin;
      if (depth >= config.max_depth || count < 2u * config.min_samples_per_leaf) continue;
      const int candidates = config.offsets_per_node;
      // At least a chunk a thread while the frontier is narrower than the threads.
      const int wanted =
          std::max(static_cast<int>(static_cast<double>(count) * candidates / kTaskEvaluations),
                   frontier.size() < static_cast<size_t>(threads) ? threads : 1);
      const int chunks = std::clamp(wanted, 1, candidates);
      for (int k = 0; k < chunks; ++k) {
        tasks.push_back({w, k * candidates / chunks, (k + 1) * candidates / chunks});
      }
    }
    std::vector<Split> found(tasks.size());
    ParallelFor(threads, tasks.size(), [&](size_t i) {
      const Task& task = tasks[i];
      const Work& work = frontier[task.work];
      found[i] = BestSplit(views, samples.data() + work.begin, work.end - work.begin, config,
                           Hash(tree_key, 3, work.node, 0), task.first, task.last);
    });
    // The highest gain; equal gains to the lowest candidate (tasks are in candidate order).
    std::vector<Split> best(frontier.size());
    for (size_t i = 0; i < tasks.size(); ++i) {
      if (found[i].gain > best[tasks[i].work].gain) best[tasks[i].work] = found[i];
    }
    std::vector<Work> next;
    std::vector<size_t> splitting;
    for (size_t w = 0; w < frontier.size(); ++w) {
      const Work& work = frontier[w];
      if (best[w].candidate < 0) {
        const size_t count = work.end - work.begin;
        std::array<float, kForestLabels> distribution{};
        for (size_t i = work.begin; i < work.end; ++i) distribution[samples[i].label] += 1.0f;
        for (float& p : distribution) p /= std::max<size_t>(1, count);
        tree.nodes[work.node].leaf = static_cast<std::int32_t>(tree.leaves.size());
        tree.leaves.push_back(distribution);
        continue;
      }
      ForestNode& node = tree.nodes[work.node];
      std::copy(best[w].u, best[w].u + 2, node.u);
      std::copy(best[w].v, best[w].v + 2, node.v);
      node.part = best[w].part;
      node.threshold = best[w].threshold;
      node.left = static_cast<std::int32_t>(tree.nodes.size());
      tree.nodes.emplace_back();
      tree.nodes.emplace_back();
      splitting.push_back(w);
    }
    std::vector<size_t> middles(frontier.size());
    ParallelFor(threads, splitting.size(), [&](size_t i) {
      const size_t w = splitting[i];
      const Split& split = best[w];
      const auto middle = std::stable_partition(
          samples.begin() + frontier[w].begin, samples.begin() + frontier[w].end,
          [&](const Sample& s) {
            return Response(views, s, split.u, split.v, split.part) < split.threshold;
          });
      middles[w] = middle - samples.begin();
    });
    for (const size_t w : splitting) {
      const int left = tree.nodes[frontier[w].node].left;
      next.push_back({left, frontier[w].begin, middles[w]});
      next.push_back({left + 1, middles[w], frontier[w].end});
    }
    frontier = std::move(next);
  }
  return tree;
}

}  // namespace handloop::tracker

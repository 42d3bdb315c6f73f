#include "tracker/decision_forest.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "tracker/internal/splitmix.h"

namespace handloop::tracker {
namespace {

// A pure function of its keys: training draws depend on nothing else.
std::uint64_t Hash(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  return internal::SplitMix64(
      internal::SplitMix64(internal::SplitMix64(internal::SplitMix64(seed) ^ a) ^ b) ^ c);
}

float Uniform(std::uint64_t bits) { return static_cast<float>((bits >> 40) * (1.0 / (1 << 24))); }

struct Sample {
  std::int32_t image;
  std::int16_t x, y;
  std::uint8_t label;
};

class DepthProbe {
 public:
  DepthProbe(float min_mm, float max_mm) : min_(min_mm), max_(max_mm) {}
  float At(const cv::Mat& depth, int x, int y) const {
    if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) return kForestBackgroundMm;
    const float z = depth.at<std::uint16_t>(y, x);
    return z < min_ || z > max_ ? kForestBackgroundMm : z;
  }
  float Feature(const cv::Mat& depth, int x, int y, const float u[2], const float v[2]) const {
    const float d = At(depth, x, y);
    const auto probe = [&](const float o[2]) {
      return At(depth, x + static_cast<int>(std::lround(o[0] / d)),
                y + static_cast<int>(std::lround(o[1] / d)));
    };
    return probe(u) - probe(v);
  }

 private:
  float min_, max_;
};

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
  float threshold = 0;
};

// The best split among candidate offsets [first, last) of a node.
Split BestSplit(const std::vector<ForestImage>& images, const std::vector<Sample>& samples,
                size_t begin, size_t end, const ForestTrainingConfig& config, std::uint64_t key,
                int first, int last, const DepthProbe& probe) {
  const size_t count = end - begin;
  std::array<double, kForestLabels> parent{};
  for (size_t i = begin; i < end; ++i) parent[samples[i].label] += 1;
  const double parent_entropy = Entropy(parent, static_cast<double>(count));
  const int thresholds = config.thresholds_per_offset;
  std::vector<float> features(count);
  std::vector<float> cuts(thresholds);
  std::vector<std::array<double, kForestLabels>> bins(thresholds + 1);
  Split best;
  for (int c = first; c < last; ++c) {
    float u[2], v[2];
    for (int axis = 0; axis < 2; ++axis) {
      u[axis] = (2 * Uniform(Hash(key, c, 0, axis)) - 1) * config.max_offset;
      v[axis] = (2 * Uniform(Hash(key, c, 1, axis)) - 1) * config.max_offset;
    }
    for (size_t i = 0; i < count; ++i) {
      const Sample& s = samples[begin + i];
      features[i] = probe.Feature(images[s.image].depth, s.x, s.y, u, v);
    }
    for (int t = 0; t < thresholds; ++t) cuts[t] = features[Hash(key, c, 2, t) % count];
    std::sort(cuts.begin(), cuts.end());
    for (auto& bin : bins) bin.fill(0.0);
    for (size_t i = 0; i < count; ++i) {
      // Bin b: cuts[b - 1] <= f < cuts[b]; left of threshold t are the bins <= t.
      const int b =
          static_cast<int>(std::upper_bound(cuts.begin(), cuts.end(), features[i]) - cuts.begin());
      bins[b][samples[begin + i].label] += 1;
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
        best.threshold = cuts[t];
      }
    }
  }
  return best;
}

}  // namespace

DecisionTree DecisionForest::TrainTree(const std::vector<ForestImage>& images,
                                       const ForestTrainingConfig& config, int tree_index) {
  if (images.empty()) throw std::invalid_argument("TrainTree: no training images");
  const DepthProbe probe(config.min_depth_mm, config.max_depth_mm);
  const std::uint64_t tree_key = Hash(config.seed, 0x74726565 /* "tree" */, tree_index, 0);
  // Bagging: the images drawn with replacement, then foreground pixels of each.
  std::vector<Sample> samples;
  for (size_t b = 0; b < images.size(); ++b) {
    const int image = static_cast<int>(Hash(tree_key, 1, b, 0) % images.size());
    const cv::Mat& depth = images[image].depth;
    std::vector<std::pair<std::int16_t, std::int16_t>> foreground;
    for (int y = 0; y < depth.rows; ++y) {
      for (int x = 0; x < depth.cols; ++x) {
        if (probe.At(depth, x, y) < kForestBackgroundMm) foreground.emplace_back(x, y);
      }
    }
    if (foreground.empty()) continue;
    for (int j = 0; j < config.pixels_per_image; ++j) {
      const auto [x, y] = foreground[Hash(tree_key, 2, b, j) % foreground.size()];
      samples.push_back({image, x, y, images[image].labels.at<std::uint8_t>(y, x)});
    }
  }
  DecisionTree tree;
  tree.index = tree_index;
  struct Work {
    int node;
    size_t begin, end;
    int depth;
  };
  tree.nodes.emplace_back();
  std::vector<Work> stack = {{0, 0, samples.size(), 0}};
  const int threads = std::max(1, config.threads);
  while (!stack.empty()) {
    const Work work = stack.back();
    stack.pop_back();
    const size_t count = work.end - work.begin;
    Split best;
    if (work.depth < config.max_depth && count >= 2u * config.min_samples_per_leaf) {
      const std::uint64_t key = Hash(tree_key, 3, work.node, 0);
      std::vector<Split> found(threads);
      std::vector<std::thread> pool;
      const int per = (config.offsets_per_node + threads - 1) / threads;
      for (int t = 0; t < threads; ++t) {
        const int first = t * per, last = std::min(config.offsets_per_node, first + per);
        auto job = [&, t, first, last] {
          found[t] =
              BestSplit(images, samples, work.begin, work.end, config, key, first, last, probe);
        };
        if (t + 1 == threads) {
          job();
        } else {
          pool.emplace_back(job);
        }
      }
      for (std::thread& thread : pool) thread.join();
      // The highest gain; equal gains to the lowest candidate: whatever the threads.
      for (const Split& split : found) {
        if (split.gain > best.gain) best = split;
      }
    }
    if (best.candidate < 0) {
      std::array<float, kForestLabels> distribution{};
      for (size_t i = work.begin; i < work.end; ++i) distribution[samples[i].label] += 1.0f;
      for (float& p : distribution) p /= std::max<size_t>(1, count);
      tree.nodes[work.node].leaf = static_cast<std::int32_t>(tree.leaves.size());
      tree.leaves.push_back(distribution);
      continue;
    }
    const auto middle = std::stable_partition(
        samples.begin() + work.begin, samples.begin() + work.end, [&](const Sample& s) {
          return probe.Feature(images[s.image].depth, s.x, s.y, best.u, best.v) < best.threshold;
        });
    const size_t split = middle - samples.begin();
    ForestNode& node = tree.nodes[work.node];
    std::copy(best.u, best.u + 2, node.u);
    std::copy(best.v, best.v + 2, node.v);
    node.threshold = best.threshold;
    node.left = static_cast<std::int32_t>(tree.nodes.size());
    tree.nodes.emplace_back();
    tree.nodes.emplace_back();
    const int left = tree.nodes[work.node].left;
    stack.push_back({left + 1, split, work.end, work.depth + 1});
    stack.push_back({left, work.begin, split, work.depth + 1});
  }
  return tree;
}

std::array<float, kForestLabels> DecisionForest::Distribution(const cv::Mat& depth, int x,
                                                              int y) const {
  const DepthProbe probe(config_.min_depth_mm, config_.max_depth_mm);
  std::array<float, kForestLabels> sum{};
  for (const DecisionTree& tree : trees_) {
    int index = 0;
    while (tree.nodes[index].left >= 0) {
      const ForestNode& node = tree.nodes[index];
      index =
          probe.Feature(depth, x, y, node.u, node.v) < node.threshold ? node.left : node.left + 1;
    }
    const auto& leaf = tree.leaves[tree.nodes[index].leaf];
    for (int l = 0; l < kForestLabels; ++l) sum[l] += leaf[l] / trees_.size();
  }
  return sum;
}

std::uint8_t DecisionForest::Label(const cv::Mat& depth, int x, int y) const {
  const DepthProbe probe(config_.min_depth_mm, config_.max_depth_mm);
  if (trees_.empty() || probe.At(depth, x, y) >= kForestBackgroundMm) return 0;
  const auto distribution = Distribution(depth, x, y);
  return static_cast<std::uint8_t>(
      std::max_element(distribution.begin(), distribution.end()) - distribution.begin());
}

void DecisionForest::Labels(const cv::Mat& depth, const std::vector<cv::Point>& pixels,
                            std::vector<std::uint8_t>* labels) const {
  labels->resize(pixels.size());
  for (size_t i = 0; i < pixels.size(); ++i) (*labels)[i] = Label(depth, pixels[i].x, pixels[i].y);
}

cv::Mat DecisionForest::Classify(const cv::Mat& depth) const {
  const DepthProbe probe(config_.min_depth_mm, config_.max_depth_mm);
  cv::Mat labels(depth.size(), CV_8UC1, cv::Scalar(0));
  if (trees_.empty()) return labels;
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      if (probe.At(depth, x, y) >= kForestBackgroundMm) continue;
      const auto distribution = Distribution(depth, x, y);
      labels.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(
          std::max_element(distribution.begin(), distribution.end()) - distribution.begin());
    }
  }
  return labels;
}

}  // namespace handloop::tracker

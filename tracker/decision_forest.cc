// Inference of the decision forest (decision_forest.h) on a flat copy of its trees;
// training is in decision_forest_training.cc, the model file in decision_forest_io.cc.
#include "tracker/decision_forest.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "tracker/internal/forest_feature.h"

namespace handloop::tracker {

void DecisionForest::AddTree(DecisionTree tree) {
  trees_.push_back(std::move(tree));
  // The flat copy inference walks: every tree's nodes in one array, a node's `next` the
  // index of its left child (right: next + 1) or ~leaf; leaves pre-divided by the tree
  // count, so their sum in tree order is Distribution()'s average bit for bit.
  flat_nodes_.clear();
  flat_leaves_.clear();
  roots_.clear();
  const float trees = static_cast<float>(trees_.size());
  for (const DecisionTree& t : trees_) {
    const auto base = static_cast<std::int32_t>(flat_nodes_.size());
    const auto leaf_base = static_cast<std::int32_t>(flat_leaves_.size() / kForestLabels);
    roots_.push_back(base);
    for (const ForestNode& node : t.nodes) {
      FlatNode flat;
      std::copy(node.u, node.u + 2, flat.u);
      std::copy(node.v, node.v + 2, flat.v);
      flat.threshold = node.threshold;
      flat.next = node.left >= 0 ? base + node.left : ~(leaf_base + node.leaf);
      flat_nodes_.push_back(flat);
    }
    for (const auto& leaf : t.leaves) {
      for (const float p : leaf) flat_leaves_.push_back(p / trees);
    }
  }
}

size_t DecisionForest::MemoryBytes() const {
  size_t bytes = sizeof *this + flat_nodes_.capacity() * sizeof(FlatNode) +
                 flat_leaves_.capacity() * sizeof(float) + roots_.capacity() * sizeof(int);
  for (const DecisionTree& tree : trees_) {
    bytes += sizeof tree + tree.nodes.capacity() * sizeof(ForestNode) +
             tree.leaves.capacity() * sizeof(tree.leaves[0]);
  }
  return bytes;
}

// Sums the leaves pixel (x, y), depth d = 1 / inverse, reaches into `sum`.
void DecisionForest::Accumulate(const internal::DepthView& view, int x, int y, float inverse,
                                float* sum) const {
  for (const std::int32_t root : roots_) {
    std::int32_t index = root;
    while (flat_nodes_[index].next >= 0) {
      const FlatNode& node = flat_nodes_[index];
      index = node.next + (view.Feature(x, y, inverse, node.u, node.v) < node.threshold ? 0 : 1);
    }
    const float* leaf =
        &flat_leaves_[static_cast<size_t>(~flat_nodes_[index].next) * kForestLabels];
    for (int l = 0; l < kForestLabels; ++l) sum[l] += leaf[l];
  }
}

std::uint8_t DecisionForest::LabelAt(const internal::DepthView& view, int x, int y) const {
  std::uint8_t label;
  const cv::Point pixel(x, y);
  LabelBatch(view, &pixel, 1, &label);
  return label;
}

// Label() of `count` pixels. Foreground pixels walk each tree kLanes at a time, one
// node of each in turn: their memory reads overlap instead of waiting one on another
// (the walk is latency-bound). Each pixel's arithmetic is Accumulate()'s.
template <typename DepthT>
void DecisionForest::LabelBatch(const DepthT& view, const cv::Point* pixels, size_t count,
                                std::uint8_t* labels) const {
  constexpr int kLanes = 16;
  size_t i = 0;
  while (i < count) {
    int xs[kLanes], ys[kLanes], slot[kLanes];
    float inverse[kLanes];
    int lanes = 0;
    for (; i < count && lanes < kLanes; ++i) {
      const float d = view.At(pixels[i].x, pixels[i].y);
      labels[i] = 0;
      if (roots_.empty() || d >= kForestBackgroundMm) continue;
      xs[lanes] = pixels[i].x, ys[lanes] = pixels[i].y, inverse[lanes] = 1.0f / d;
      slot[lanes++] = static_cast<int>(i);
    }
    float sum[kLanes][kForestLabels] = {};
    for (const std::int32_t root : roots_) {
      std::int32_t index[kLanes];
      for (int k = 0; k < lanes; ++k) index[k] = root;
      for (bool walking = true; walking;) {
        walking = false;
        for (int k = 0; k < lanes; ++k) {
          const FlatNode& node = flat_nodes_[index[k]];
          if (node.next < 0) continue;
          walking = true;
          index[k] =
              node.next +
              (view.Feature(xs[k], ys[k], inverse[k], node.u, node.v) < node.threshold ? 0 : 1);
        }
      }
      for (int k = 0; k < lanes; ++k) {
        const float* leaf =
            &flat_leaves_[static_cast<size_t>(~flat_nodes_[index[k]].next) * kForestLabels];
        for (int l = 0; l < kForestLabels; ++l) sum[k][l] += leaf[l];
      }
    }
    for (int k = 0; k < lanes; ++k) {
      int best = 0;
      for (int l = 1; l < kForestLabels; ++l) best = sum[k][l] > sum[k][best] ? l : best;
      labels[slot[k]] = static_cast<std::uint8_t>(best);
    }
  }
}

internal::DepthView DecisionForest::View(const cv::Mat& depth) const {
  if (depth.type() != CV_16UC1) {
    throw std::invalid_argument("DecisionForest: depth is not CV_16UC1");
  }
  return internal::DepthView(depth, config_.min_depth_mm, config_.max_depth_mm,
                             kForestBackgroundMm);
}

std::array<float, kForestLabels> DecisionForest::Distribution(const cv::Mat& depth, int x,
                                                              int y) const {
  const internal::DepthView view = View(depth);
  std::array<float, kForestLabels> sum{};
  const float d = view.At(x, y);
  Accumulate(view, x, y, 1.0f / d, sum.data());
  return sum;
}

std::uint8_t DecisionForest::Label(const cv::Mat& depth, int x, int y) const {
  return LabelAt(View(depth), x, y);
}

void DecisionForest::Labels(const cv::Mat& depth, const std::vector<cv::Point>& pixels,
                            std::vector<std::uint8_t>* labels) const {
  labels->resize(pixels.size());
  const cv::Mat clean = Cleaned(depth);
  LabelBatch(internal::CleanDepthView(clean, 0, 0, kForestBackgroundMm), pixels.data(),
             pixels.size(), labels->data());
}

cv::Mat DecisionForest::Cleaned(const cv::Mat& depth) const {
  const internal::DepthView view = View(depth);
  cv::Mat clean(depth.size(), CV_16UC1);
  for (int y = 0; y < depth.rows; ++y) {
    auto* row = clean.ptr<std::uint16_t>(y);
    for (int x = 0; x < depth.cols; ++x) row[x] = static_cast<std::uint16_t>(view.At(x, y));
  }
  return clean;
}

cv::Mat DecisionForest::Classify(const cv::Mat& depth) const {
  const cv::Mat clean = Cleaned(depth);
  const internal::CleanDepthView view(clean, 0, 0, kForestBackgroundMm);
  cv::Mat labels(depth.size(), CV_8UC1, cv::Scalar(0));
  if (trees_.empty()) return labels;
  std::vector<cv::Point> pixels;
  std::vector<std::uint8_t> found;
  for (int y = 0; y < depth.rows; ++y) {
    pixels.clear();
    for (int x = 0; x < depth.cols; ++x) {
      if (view.At(x, y) < kForestBackgroundMm) pixels.emplace_back(x, y);
    }
    found.resize(pixels.size());
    LabelBatch(view, pixels.data(), pixels.size(), found.data());
    auto* row = labels.ptr<std::uint8_t>(y);
    for (size_t i = 0; i < pixels.size(); ++i) row[pixels[i].x] = found[i];
  }
  return labels;
}

}  // namespace handloop::tracker

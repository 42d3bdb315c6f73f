// Inference of the decision forest (decision_forest.h) on a flat copy of its trees;
// training is in decision_forest_training.cc, the model file in decision_forest_io.cc.
#include "tracker/decision_forest.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "tracker/internal/forest_feature.h"

namespace handloop::tracker {
namespace {

// The fast walk keeps probe offsets in int16 and the padded image's row in int16.
constexpr int kMaxBorder = 1000;

// f < t for an integer f is f < ceil(t); +-inf and NaN clamp to the same outcomes.
std::int32_t IntegerThreshold(float t) {
  if (std::isnan(t)) return INT_MIN;
  if (t >= 1e9f) return INT_MAX;
  if (t <= -1e9f) return INT_MIN;
  return static_cast<std::int32_t>(std::ceil(t));
}

// AddTree's contract: every index in range, children after their parent (so every
// path ends in a leaf), offsets that keep pixel coordinates within int.
void CheckTreeIsSafe(const DecisionTree& tree) {
  const auto nodes = static_cast<std::int64_t>(tree.nodes.size());
  const auto leaves = static_cast<std::int64_t>(tree.leaves.size());
  if (nodes == 0) throw std::invalid_argument("forest tree: no nodes");
  if (tree.stage != 0 && tree.stage != 1) {
    throw std::invalid_argument("forest tree: stage " + std::to_string(tree.stage) + " (0 or 1)");
  }
  for (std::int64_t i = 0; i < nodes; ++i) {
    const ForestNode& node = tree.nodes[i];
    const bool inner = node.left >= 0;
    const std::int64_t left = node.left;  // left + 1 must not overflow
    if (inner ? (left <= i || left + 1 >= nodes) : (node.leaf < 0 || node.leaf >= leaves)) {
      throw std::invalid_argument("forest tree: node " + std::to_string(i) +
                                  " refers outside its tree");
    }
    if (inner &&
        (node.part < 0 || node.part >= kForestLabels || (tree.stage == 0 && node.part != 0))) {
      throw std::invalid_argument("forest tree: node " + std::to_string(i) + " reads part " +
                                  std::to_string(node.part) + " (stage " +
                                  std::to_string(tree.stage) + ")");
    }
    for (const float offset : {node.u[0], node.u[1], node.v[0], node.v[1]}) {
      if (inner && !(std::abs(offset) <= kMaxForestOffset)) {
        throw std::invalid_argument("forest tree: node " + std::to_string(i) + " has offset " +
                                    std::to_string(offset) + " (at most " +
                                    std::to_string(kMaxForestOffset) + " pixel-mm)");
      }
    }
  }
}

// The pixels of depth in the working volume [low, high] (DepthView::Foreground), in
// row order.
std::vector<cv::Point> ForegroundPixels(const cv::Mat& depth, float low, float high) {
  std::vector<cv::Point> pixels;
  pixels.reserve(depth.total() / 4);
  for (int y = 0; y < depth.rows; ++y) {
    const std::uint16_t* row = depth.ptr<std::uint16_t>(y);
    for (int x = 0; x < depth.cols; ++x) {
      const float z = row[x];  // DepthView::At()'s test
      if (!(z < low || z > high)) pixels.emplace_back(x, y);
    }
  }
  return pixels;
}

}  // namespace

void DecisionForest::AddTree(DecisionTree tree) {
  CheckTreeIsSafe(tree);
  if (tree.stage == 0 && HasSecondStage()) {
    throw std::invalid_argument("forest tree " + std::to_string(tree.index) +
                                ": a first-stage tree after second-stage ones");
  }
  if (tree.stage == 1 && trees_.empty()) {
    throw std::invalid_argument("forest tree " + std::to_string(tree.index) +
                                ": a second-stage tree without first-stage trees");
  }
  first_stage_trees_ += tree.stage == 0 ? 1 : 0;  // the first stage comes first
  trees_.push_back(std::move(tree));
  // The flat copy: every tree's nodes in one array, leaves pre-divided by the tree
  // count, so their sum in tree order is Distribution()'s average bit for bit.
  flat_nodes_.clear();
  flat_leaf_.clear();
  flat_part_.clear();
  flat_leaves_.clear();
  roots_.clear();
  steps_.clear();
  float reach = 0;  // the largest |offset| coordinate
  for (const DecisionTree& t : trees_) {
    // Leaves are averaged over their stage's trees.
    const float trees = static_cast<float>(
        t.stage == 0 ? first_stage_trees_ : static_cast<int>(trees_.size()) - first_stage_trees_);
    const auto base = static_cast<std::int32_t>(flat_nodes_.size());
    const auto leaf_base = static_cast<std::int32_t>(flat_leaves_.size() / kForestLabels);
    roots_.push_back(base);
    std::vector<int> depth(t.nodes.size(), 0);
    int deepest = 0;
    for (size_t i = 0; i < t.nodes.size(); ++i) {
      const ForestNode& node = t.nodes[i];
      FlatNode flat{};
      if (node.left >= 0) {
        std::copy(node.u, node.u + 2, flat.uv);
        std::copy(node.v, node.v + 2, flat.uv + 2);
        flat.threshold = IntegerThreshold(node.threshold);
        flat.next = base + node.left;
        for (const float o : flat.uv) reach = std::max(reach, std::abs(o));
        // Children come after their parents, so depth[i] is final here: the longest
        // path to node i, also where a damaged model lets two parents share a child
        // (forest_fuzzer: the walk then stopped short of a leaf).
        for (const std::int32_t child : {node.left, node.left + 1}) {
          depth[child] = std::max(depth[child], depth[i] + 1);
        }
        flat_leaf_.push_back(-1);
      } else {
        flat.threshold = INT_MAX;
        flat.next = base + static_cast<std::int32_t>(i);
        flat_leaf_.push_back(leaf_base + node.leaf);
        deepest = std::max(deepest, depth[i]);
      }
      flat_nodes_.push_back(flat);
      flat_part_.push_back(node.left >= 0 ? node.part : 0);
    }
    steps_.push_back(deepest);
    for (const auto& leaf : t.leaves) {
      for (const float p : leaf) flat_leaves_.push_back(p / trees);
    }
  }
  // A foreground pixel is at least min_depth_mm away: no probe goes further than
  // reach / min_depth_mm (+1 for the rounding, +1 for float error).
  const double border = config_.min_depth_mm >= 1 ? reach / config_.min_depth_mm + 2 : 1e9;
  border_ = border <= kMaxBorder ? static_cast<int>(border) : 0;
}

size_t DecisionForest::MemoryBytes() const {
  size_t bytes = sizeof *this + flat_nodes_.capacity() * sizeof(FlatNode) +
                 (flat_leaf_.capacity() + flat_part_.capacity()) * sizeof(std::int32_t) +
                 flat_leaves_.capacity() * sizeof(float) +
                 (roots_.capacity() + steps_.capacity()) * sizeof(std::int32_t);
  for (const DecisionTree& tree : trees_) {
    bytes += sizeof tree + tree.nodes.capacity() * sizeof(ForestNode) +
             tree.leaves.capacity() * sizeof(tree.leaves[0]);
  }
  return bytes;
}

DecisionForest DecisionForest::FirstStage() const {
  DecisionForest first(config_);
  for (int t = 0; t < first_stage_trees_; ++t) first.AddTree(trees_[t]);
  return first;
}

// Sums the leaves pixel (x, y), depth d, reaches in the trees of `stage` into `sum`,
// in tree order.
void DecisionForest::Accumulate(const internal::DepthView& view, int x, int y, float d, int stage,
                                float* sum) const {
  const int first = stage == 0 ? 0 : first_stage_trees_;
  const int last = stage == 0 ? first_stage_trees_ : static_cast<int>(trees_.size());
  const float trees = static_cast<float>(last - first);
  const float inverse = 1.0f / d;
  const auto first_stage_label = [&](int px, int py) {
    return view.Foreground(px, py) ? ReferenceLabel(view, px, py, 0) : 0;
  };
  for (int t = first; t < last; ++t) {
    const DecisionTree& tree = trees_[t];
    const ForestNode* node = &tree.nodes[0];
    while (node->left >= 0) {
      const float f = node->part == 0 ? view.Feature(x, y, d, inverse, node->u, node->v)
                                      : internal::ContextFeature(x, y, inverse, node->u, node->v,
                                                                 node->part, first_stage_label);
      node = &tree.nodes[node->left + (f < node->threshold ? 0 : 1)];
    }
    const auto& leaf = tree.leaves[node->leaf];
    for (int l = 0; l < kForestLabels; ++l) sum[l] += leaf[l] / trees;
  }
}

std::uint8_t DecisionForest::ReferenceLabel(const internal::DepthView& view, int x, int y,
                                            int stage) const {
  if (trees_.empty() || !view.Foreground(x, y)) return 0;
  const float d = view.At(x, y);
  float sum[kForestLabels] = {};
  Accumulate(view, x, y, d, stage, sum);
  int best = 0;
  for (int l = 1; l < kForestLabels; ++l) best = sum[l] > sum[best] ? l : best;
  return static_cast<std::uint8_t>(best);
}

// The fast walk: kLanes pixels through a tree at once for a fixed number of steps
// (their reads overlap; no branch on leaves), a node's four offsets rounded as one
// SSE2 vector of ReferenceLabel()'s IEEE operations and turned into two index offsets
// by one multiply-add; a second-stage node reads the label plane instead, as the
// indicator of its part. The same leaves, so the same sums in the same order: the same
// labels. Inlined into LabelBatch: as a call (GCC's .isra clone) it ran 16% slower
// at 7% fewer instructions (BM_ForestInfer, interleaved runs; callgrind).
template <bool kSecondStage>
__attribute__((always_inline)) inline void DecisionForest::WalkBatch(
    const internal::DepthView& view, const std::uint16_t* image, int width,
    std::ptrdiff_t plane_size, const cv::Point* pixels, size_t count, std::uint8_t* labels) const {
#if defined(__SSE2__)
  const int border = border_;
  const size_t first_tree = kSecondStage ? first_stage_trees_ : 0;
  const size_t last_tree = kSecondStage ? trees_.size() : first_stage_trees_;
  const __m128i stride =
      _mm_setr_epi16(1, static_cast<short>(width), 1, static_cast<short>(width), 0, 0, 0, 0);
  const __m128 sign = _mm_set1_ps(-0.0f), half = _mm_set1_ps(0.5f);
  constexpr int kLanes = 16;
  size_t i = 0;
  while (i < count) {
    const std::uint16_t* here[kLanes];  // the pixel in the depth plane
    float inverse[kLanes];
    int cap[kLanes];  // the deepest a probe reads: d + far_clamp_mm, or any depth
    int slot[kLanes];
    int lanes = 0;
    for (; i < count && lanes < kLanes; ++i) {
      labels[i] = 0;
      if (!view.Foreground(pixels[i].x, pixels[i].y)) continue;
      const float d = view.At(pixels[i].x, pixels[i].y);
      here[lanes] =
          image + static_cast<std::ptrdiff_t>(pixels[i].y + border) * width + pixels[i].x + border;
      inverse[lanes] = 1.0f / d;
      cap[lanes] = config_.far_clamp_mm > 0 ? static_cast<int>(d + config_.far_clamp_mm) : INT_MAX;
      slot[lanes++] = static_cast<int>(i);
    }
    float sum[kLanes][kForestLabels] = {};
    for (size_t t = first_tree; t < last_tree; ++t) {
      std::int32_t index[kLanes];
      for (int k = 0; k < lanes; ++k) index[k] = roots_[t];
      for (int step = 0; step < steps_[t]; ++step) {
        for (int k = 0; k < lanes; ++k) {
          const FlatNode& node = flat_nodes_[index[k]];
          const __m128 o = _mm_mul_ps(_mm_loadu_ps(node.uv), _mm_set1_ps(inverse[k]));
          const __m128i r = _mm_cvttps_epi32(_mm_add_ps(o, _mm_or_ps(_mm_and_ps(o, sign), half)));
          // (ux + uy * width, vx + vy * width) in the low two int32.
          const __m128i offsets = _mm_madd_epi16(_mm_packs_epi32(r, r), stride);
          int f;
          if constexpr (!kSecondStage) {
            const int a = std::min<int>(here[k][_mm_cvtsi128_si32(offsets)], cap[k]);
            const int b =
                std::min<int>(here[k][_mm_cvtsi128_si32(_mm_srli_si128(offsets, 4))], cap[k]);
            f = a - b;
          } else {
            // Without a branch on the node's kind: the plane it reads, both responses,
            // then the one it has.
            const int part = flat_part_[index[k]];
            const std::uint16_t* plane = here[k] + (part != 0 ? plane_size : 0);
            const int a_raw = plane[_mm_cvtsi128_si32(offsets)];
            const int b_raw = plane[_mm_cvtsi128_si32(_mm_srli_si128(offsets, 4))];
            const int depth_f = std::min(a_raw, cap[k]) - std::min(b_raw, cap[k]);
            const int context_f = (a_raw == part ? 1 : 0) - (b_raw == part ? 1 : 0);
            f = part != 0 ? context_f : depth_f;
          }
          index[k] = node.next + (f < node.threshold ? 0 : 1);
        }
      }
      for (int k = 0; k < lanes; ++k) {
        const float* leaf =
            &flat_leaves_[static_cast<size_t>(flat_leaf_[index[k]]) * kForestLabels];
        for (int l = 0; l < kForestLabels; ++l) sum[k][l] += leaf[l];
      }
    }
    for (int k = 0; k < lanes; ++k) {
      int best = 0;
      for (int l = 1; l < kForestLabels; ++l) best = sum[k][l] > sum[k][best] ? l : best;
      labels[slot[k]] = static_cast<std::uint8_t>(best);
    }
  }
#else
  (void)view, (void)image, (void)width, (void)plane_size, (void)pixels, (void)count, (void)labels;
#endif
}

// The frame cleaned once into planes padded by border_ pixels (a probe reads without
// a bounds check): the depth, and with a second stage the first stage's labels; then
// the fast walk of the output stage.
void DecisionForest::LabelBatch(const cv::Mat& depth, const cv::Point* pixels, size_t count,
                                std::uint8_t* labels) const {
  const internal::DepthView view = View(depth);
  const int border = border_;
  const int width = depth.cols + 2 * border;
  const int stage = OutputStage();
#if defined(__SSE2__)
  // Integer depths in the padded image: a hole value or clamp with a fraction or
  // beyond the background's depth reads the reference.
  const bool fast = border > 0 && width <= SHRT_MAX && !trees_.empty() &&
                    config_.hole_mm == std::floor(config_.hole_mm) && config_.hole_mm >= 0 &&
                    config_.hole_mm <= kForestBackgroundMm &&
                    config_.far_clamp_mm == std::floor(config_.far_clamp_mm) &&
                    config_.far_clamp_mm >= 0 && config_.far_clamp_mm <= kForestBackgroundMm;
#else
  const bool fast = false;
#endif
  if (!fast) {
    for (size_t i = 0; i < count; ++i) {
      labels[i] = ReferenceLabel(view, pixels[i].x, pixels[i].y, stage);
    }
    return;
  }
  // The depth plane, then with a second stage the plane of the first stage's labels
  // (0 off the foreground and in the border).
  const auto background = static_cast<std::uint16_t>(kForestBackgroundMm);
  const auto hole = static_cast<std::uint16_t>(config_.hole_mm);
  const std::ptrdiff_t plane_size = static_cast<std::ptrdiff_t>(width) * (depth.rows + 2 * border);
  std::vector<std::uint16_t> padded(plane_size * (stage + 1), background);
  const float low = config_.min_depth_mm, high = config_.max_depth_mm;
  for (int y = 0; y < depth.rows; ++y) {
    const std::uint16_t* in = depth.ptr<std::uint16_t>(y);
    std::uint16_t* row = &padded[static_cast<size_t>(y + border) * width + border];
    for (int x = 0; x < depth.cols; ++x) {
      const float z = in[x];  // DepthView::At()'s test
      row[x] = in[x] == 0 ? hole : z < low || z > high ? background : in[x];
    }
  }
  if (stage == 0) {
    WalkBatch<false>(view, padded.data(), width, plane_size, pixels, count, labels);
    return;
  }
  std::uint16_t* first_labels = padded.data() + plane_size;
  std::fill(first_labels, first_labels + plane_size, std::uint16_t{0});
  const std::vector<cv::Point> foreground = ForegroundPixels(depth, low, high);
  std::vector<std::uint8_t> found(foreground.size());
  WalkBatch<false>(view, padded.data(), width, plane_size, foreground.data(), foreground.size(),
                   found.data());
  for (size_t i = 0; i < foreground.size(); ++i) {
    first_labels[static_cast<size_t>(foreground[i].y + border) * width + foreground[i].x + border] =
        found[i];
  }
  WalkBatch<true>(view, padded.data(), width, plane_size, pixels, count, labels);
}

internal::DepthView DecisionForest::View(const cv::Mat& depth) const {
  if (depth.type() != CV_16UC1) {
    throw std::invalid_argument("DecisionForest: depth is not CV_16UC1");
  }
  return internal::DepthView(depth, config_.min_depth_mm, config_.max_depth_mm, kForestBackgroundMm,
                             config_.hole_mm, config_.far_clamp_mm);
}

std::array<float, kForestLabels> DecisionForest::Distribution(const cv::Mat& depth, int x,
                                                              int y) const {
  const internal::DepthView view = View(depth);
  std::array<float, kForestLabels> sum{};
  const float d = view.At(x, y);
  Accumulate(view, x, y, d, OutputStage(), sum.data());
  return sum;
}

std::uint8_t DecisionForest::Label(const cv::Mat& depth, int x, int y) const {
  return ReferenceLabel(View(depth), x, y, OutputStage());
}

void DecisionForest::Labels(const cv::Mat& depth, const std::vector<cv::Point>& pixels,
                            std::vector<std::uint8_t>* labels) const {
  labels->resize(pixels.size());
  LabelBatch(depth, pixels.data(), pixels.size(), labels->data());
}

cv::Mat DecisionForest::Classify(const cv::Mat& depth) const {
  View(depth);  // refuses another type
  cv::Mat labels(depth.size(), CV_8UC1, cv::Scalar(0));
  if (trees_.empty()) return labels;
  const std::vector<cv::Point> pixels =
      ForegroundPixels(depth, config_.min_depth_mm, config_.max_depth_mm);
  std::vector<std::uint8_t> found(pixels.size());
  LabelBatch(depth, pixels.data(), pixels.size(), found.data());
  for (size_t i = 0; i < pixels.size(); ++i) labels.at<std::uint8_t>(pixels[i]) = found[i];
  return labels;
}

}  // namespace handloop::tracker

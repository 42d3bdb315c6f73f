// Per-pixel hand part classification with a randomized decision forest (paper section
// 4.3, after Shotton et al. 2011): depth-invariant offset features, information-gain
// training with bagging, and inference on foreground pixels.
//
// Feature of pixel x with offsets (u, v) in pixel-millimetres:
//   f(x) = D(x + u / d(x)) - D(x + v / d(x)),
// d(x) the depth at x in mm, D(p) the depth at p or kForestBackgroundMm when p is
// outside the image, has no measurement or lies outside the working volume, and with
// far_clamp_mm > 0 at most d(x) + far_clamp_mm (a probe far behind the pixel, off the
// hand, reads the same whatever lies there); u / d(x)
// is computed as u * (1 / d(x)) and rounded to the nearest pixel, halves away from zero
// (tracker/internal/forest_feature.h, shared by training and inference). A node sends a
// pixel left when f < threshold. tracker/FOREST.md has the training, the file format
// and the default forest.
#ifndef HANDLOOP_TRACKER_DECISION_FOREST_H_
#define HANDLOOP_TRACKER_DECISION_FOREST_H_

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace handloop::tracker {
namespace internal {
struct DepthView;
}  // namespace internal

inline constexpr int kForestLabels = 13;  // 0 = not hand, 1-12 the parts (DESIGN.md)
inline constexpr float kForestBackgroundMm = 10000.0f;

struct ForestTrainingConfig {
  int max_depth = 20;
  int pixels_per_image = 500;      // foreground pixels drawn per training image
  float hand_fraction = 0.0f;      // share of them drawn from the hand (label != 0) only
  float part_balance = 0.0f;       // share of those drawn part-balanced (a part, then a pixel)
  int offsets_per_node = 100;      // candidate (u, v) pairs per node
  int thresholds_per_offset = 10;  // candidate thresholds per pair
  int min_samples_per_leaf = 10;
  float max_offset = 60000.0f;  // |u|, |v| per axis, pixel-mm (150 px at 400 mm)
  float unary_fraction = 0.5f;  // share of candidates with v = 0: f = D(x + u / d) - d
  float offset_power = 1.0f;    // |u| = max_offset * U^power per axis: > 1 favours short ones
  float min_depth_mm = 150.0f;  // the working volume: foreground
  // What a probe on a pixel without a measurement reads (the sensor saturates on near
  // hands: holes in the hand, not background); kForestBackgroundMm: as background.
  float hole_mm = 10000.0f;
  // A probe deeper than d(x) + far_clamp_mm reads d(x) + far_clamp_mm; 0: no clamp
  // (Shotton et al.'s feature). Walls and the background behind the hand then look
  // alike, as a segmented background would (tracker/FOREST.md: +2.3 points).
  float far_clamp_mm = 0.0f;
  float max_depth_mm = 600.0f;
  // Second-stage trees (auto-context): the share of their candidates that read the
  // first stage's labels (ContextFeature) instead of the depth.
  float context_fraction = 0.5f;
  std::uint64_t seed = 1;
  int threads = 1;  // the result does not depend on it
};

struct ForestImage {
  cv::Mat depth;   // CV_16UC1, mm
  cv::Mat labels;  // CV_8UC1, 0..12
  // The first stage's labels of depth (CV_8UC1, DecisionForest::Classify of a forest of
  // first-stage trees): needed to train a second-stage tree only.
  cv::Mat first_stage;
};

struct ForestNode {
  float u[2] = {0, 0};
  float v[2] = {0, 0};
  float threshold = 0;
  std::int32_t left = -1;  // children at left, left + 1; -1: a leaf
  std::int32_t leaf = -1;  // index into the tree's leaves
  // 0: the depth feature; 1-12 (second-stage trees only): the context feature of that
  // part, on the first stage's labels (tracker/internal/forest_feature.h).
  std::int32_t part = 0;
};

// Inference takes 1 / d for a depth d in the volume: with d >= 1 mm an offset of at
// most this many pixel-mm stays a valid int pixel coordinate.
constexpr float kMaxForestOffset = 16777216.0f;  // 2^24

struct DecisionTree {
  std::int32_t index = 0;  // which tree of the forest: it keys its bag and candidates
  // 0: a first-stage tree (depth features); 1: a second-stage tree, which also reads the
  // labels of the forest's first-stage trees (auto-context, tracker/FOREST.md).
  std::int32_t stage = 0;
  std::vector<ForestNode> nodes;                         // nodes[0] is the root
  std::vector<std::array<float, kForestLabels>> leaves;  // class distributions
};

class DecisionForest {
 public:
  DecisionForest() = default;
  explicit DecisionForest(ForestTrainingConfig config) : config_(config) {}

  // Trains tree `tree_index` of `stage` (its own bag of images and candidates, so trees
  // trained as separate jobs merge into the forest one job trains). Stage 1 needs every
  // image's first_stage labels.
  static DecisionTree TrainTree(const std::vector<ForestImage>& images,
                                const ForestTrainingConfig& config, int tree_index, int stage = 0);

  // Throws std::invalid_argument naming the node if the tree cannot be walked safely:
  // a child or leaf index outside the tree, a child before its parent, or an offset
  // beyond kMaxForestOffset (the model reader relies on this); also a stage other than
  // 0 or 1, a first-stage tree after a second-stage one, a second-stage tree without
  // first-stage trees, and a part outside 0-12 (or not 0 in a first-stage tree).
  void AddTree(DecisionTree tree);
  const std::vector<DecisionTree>& trees() const { return trees_; }
  const ForestTrainingConfig& config() const { return config_; }

  // With second-stage trees the forest's output is theirs, averaged; the first stage
  // only supplies their context labels.
  bool HasSecondStage() const { return !trees_.empty() && trees_.back().stage == 1; }
  // The first-stage trees alone, as a forest (the labels a second stage reads).
  DecisionForest FirstStage() const;

  // The averaged class distribution at pixel (x, y) of depth (CV_16UC1).
  std::array<float, kForestLabels> Distribution(const cv::Mat& depth, int x, int y) const;
  // The part label of pixel (x, y) of depth (CV_16UC1, mm), for the tracker's per-quad
  // majority vote: the argmax of Distribution(depth, x, y), ties to the lower label.
  // 0 when (x, y) is outside the image, its depth is outside the working volume
  // [min_depth_mm, max_depth_mm] (no measurement included), or the forest has no trees.
  // Deterministic: a pure function of the model, the depth image and (x, y); thread-safe
  // (const, no mutable state). Classify(depth).at<uint8_t>(y, x) == Label(depth, x, y).
  std::uint8_t Label(const cv::Mat& depth, int x, int y) const;
  // Label() of each pixel in `pixels` (x, y), in order, into `labels` (resized).
  void Labels(const cv::Mat& depth, const std::vector<cv::Point>& pixels,
              std::vector<std::uint8_t>* labels) const;
  // Labels (CV_8UC1) of the foreground pixels, 0 elsewhere.
  cv::Mat Classify(const cv::Mat& depth) const;

  // Bytes this object holds (trees, their flat copy for inference, the object itself).
  size_t MemoryBytes() const;

  // Versioned binary format: magic, version, config, trees, FNV-1a checksum.
  std::string Serialize() const;
  // Throws std::invalid_argument naming the problem (magic, version, size, checksum).
  static DecisionForest Deserialize(const std::string& bytes);

 private:
  // A node of the flat copy inference walks. A leaf points to itself (offsets 0,
  // threshold INT_MAX: f = 0 goes left), so every pixel walks a tree's depth steps
  // without a branch on where it is.
  struct FlatNode {
    float uv[4];             // u[0], u[1], v[0], v[1]
    std::int32_t threshold;  // ceil(threshold): the responses are integers, same choices
    std::int32_t next;       // the left child (right: next + 1); a leaf: itself
  };
  internal::DepthView View(const cv::Mat& depth) const;
  // The per-pixel reference: the trees of `stage` as trained, walked one pixel at a
  // time (a second stage's context probes take ReferenceLabel of the first).
  void Accumulate(const internal::DepthView& view, int x, int y, float d, int stage,
                  float* sum) const;
  std::uint8_t ReferenceLabel(const internal::DepthView& view, int x, int y, int stage) const;
  // Labels of `count` pixels of depth, the fast walk when the border fits (else the
  // reference); the same labels.
  void LabelBatch(const cv::Mat& depth, const cv::Point* pixels, size_t count,
                  std::uint8_t* labels) const;
  // The fast walk of the trees of one stage over `count` pixels of the padded planes
  // (depth, then with a second stage the first stage's labels, plane_size apart).
  template <bool kSecondStage>
  void WalkBatch(const internal::DepthView& view, const std::uint16_t* image, int width,
                 std::ptrdiff_t plane_size, const cv::Point* pixels, size_t count,
                 std::uint8_t* labels) const;
  int OutputStage() const { return HasSecondStage() ? 1 : 0; }

  ForestTrainingConfig config_;
  std::vector<DecisionTree> trees_;
  std::vector<FlatNode> flat_nodes_;
  std::vector<std::int32_t> flat_leaf_;  // per flat node: its leaf in flat_leaves_, or -1
  // Per flat node: ForestNode::part, apart from the nodes so that a first-stage walk
  // reads 24 bytes a node (with the part in them, 28 bytes, it ran about 10% slower).
  std::vector<std::int32_t> flat_part_;
  std::vector<float> flat_leaves_;  // kForestLabels a leaf, divided by its stage's tree count
  std::vector<std::int32_t> roots_;
  std::vector<std::int32_t> steps_;  // per tree: its deepest leaf's depth
  int first_stage_trees_ = 0;        // trees_[0, first_stage_trees_) are stage 0
  int border_ = 0;                   // pixels any probe can reach beyond the image; 0: no fast walk
};

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_DECISION_FOREST_H_

// Per-pixel hand part classification with a randomized decision forest (paper section
// 4.3, after Shotton et al. 2011): depth-invariant offset features, information-gain
// training with bagging, and inference on foreground pixels.
//
// Feature of pixel x with offsets (u, v) in pixel-millimetres:
//   f(x) = D(x + u / d(x)) - D(x + v / d(x)),
// d(x) the depth at x in mm, D(p) the depth at p or kForestBackgroundMm when p is
// outside the image, has no measurement or lies outside the working volume.
#ifndef HANDLOOP_TRACKER_DECISION_FOREST_H_
#define HANDLOOP_TRACKER_DECISION_FOREST_H_

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace handloop::tracker {

inline constexpr int kForestLabels = 13;  // 0 = not hand, 1-12 the parts (DESIGN.md)
inline constexpr float kForestBackgroundMm = 10000.0f;

struct ForestTrainingConfig {
  int max_depth = 20;
  int pixels_per_image = 500;      // foreground pixels drawn per training image
  int offsets_per_node = 100;      // candidate (u, v) pairs per node
  int thresholds_per_offset = 10;  // candidate thresholds per pair
  int min_samples_per_leaf = 10;
  float max_offset = 60000.0f;  // |u|, |v| per axis, pixel-mm (150 px at 400 mm)
  float min_depth_mm = 150.0f;  // the working volume: foreground
  float max_depth_mm = 600.0f;
  std::uint64_t seed = 1;
  int threads = 1;  // the result does not depend on it
};

struct ForestImage {
  cv::Mat depth;   // CV_16UC1, mm
  cv::Mat labels;  // CV_8UC1, 0..12
};

struct ForestNode {
  float u[2] = {0, 0};
  float v[2] = {0, 0};
  float threshold = 0;
  std::int32_t left = -1;  // children at left, left + 1; -1: a leaf
  std::int32_t leaf = -1;  // index into the tree's leaves
};

struct DecisionTree {
  std::int32_t index = 0;  // which tree of the forest: it keys its bag and candidates
  std::vector<ForestNode> nodes;                         // nodes[0] is the root
  std::vector<std::array<float, kForestLabels>> leaves;  // class distributions
};

class DecisionForest {
 public:
  DecisionForest() = default;
  explicit DecisionForest(ForestTrainingConfig config) : config_(config) {}

  // Trains tree `tree_index` (its own bag of images and candidates, so trees trained
  // as separate jobs merge into the forest one job trains).
  static DecisionTree TrainTree(const std::vector<ForestImage>& images,
                                const ForestTrainingConfig& config, int tree_index);

  void AddTree(DecisionTree tree) { trees_.push_back(std::move(tree)); }
  const std::vector<DecisionTree>& trees() const { return trees_; }
  const ForestTrainingConfig& config() const { return config_; }

  // The averaged class distribution at pixel (x, y) of depth (CV_16UC1).
  std::array<float, kForestLabels> Distribution(const cv::Mat& depth, int x, int y) const;
  // Labels (CV_8UC1) of the foreground pixels, 0 elsewhere.
  cv::Mat Classify(const cv::Mat& depth) const;

  // Versioned binary format: magic, version, config, trees, FNV-1a checksum.
  std::string Serialize() const;
  // Throws std::invalid_argument naming the problem (magic, version, size, checksum).
  static DecisionForest Deserialize(const std::string& bytes);

 private:
  ForestTrainingConfig config_;
  std::vector<DecisionTree> trees_;
};

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_DECISION_FOREST_H_

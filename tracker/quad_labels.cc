#include "tracker/quad_labels.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace handloop::tracker {
namespace {

std::uint8_t ForestLabel(const DecisionForest& forest, const cv::Mat& depth, int x, int y) {
  const std::array<float, kForestLabels> distribution = forest.Distribution(depth, x, y);
  return static_cast<std::uint8_t>(std::max_element(distribution.begin(), distribution.end()) -
                                   distribution.begin());
}

}  // namespace

QuadLabelStats LabelQuads(const DecisionForest& forest, const cv::Mat& depth,
                          const cv::Mat& filtered, std::vector<ImageGaussian>* gaussians) {
  QuadLabelStats stats;
  for (ImageGaussian& quad : *gaussians) {
    // The centre is x0 + (size - 1) / 2, exactly representable.
    const int x0 = static_cast<int>(std::lround(quad.center.x() - 0.5 * (quad.size - 1)));
    const int y0 = static_cast<int>(std::lround(quad.center.y() - 0.5 * (quad.size - 1)));
    const int x1 = std::min(depth.cols, x0 + quad.size);
    const int y1 = std::min(depth.rows, y0 + quad.size);
    std::array<int, kForestLabels> votes{};
    for (int y = y0; y < y1; ++y) {
      const std::uint16_t* valid = filtered.ptr<std::uint16_t>(y);
      for (int x = x0; x < x1; ++x) {
        if (valid[x] == 0) continue;
        ++votes[ForestLabel(forest, depth, x, y)];
        ++stats.pixels_classified;
      }
    }
    // max_element returns the first maximum: ties to the lower label.
    quad.label =
        static_cast<std::uint8_t>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    if (quad.label != 0) ++stats.hand_quads;
  }
  return stats;
}

}  // namespace handloop::tracker

#include "tracker/quad_labels.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace handloop::tracker {

QuadLabelStats LabelQuads(const DecisionForest& forest, const cv::Mat& depth,
                          const cv::Mat& filtered, std::vector<ImageGaussian>* gaussians,
                          int votes_per_side) {
  // Every voting pixel first, quad after quad, so the forest labels them in one batch
  // (it walks several pixels through a tree at once).
  std::vector<cv::Point> pixels;
  std::vector<size_t> first_pixel;  // of each quad, into pixels
  first_pixel.reserve(gaussians->size() + 1);
  // The valid pixels of [x0, x1) x [y0, y1) every `stride` pixels from (x0 + offset,
  // y0 + offset), appended to pixels.
  const auto add_pixels = [&](int x0, int y0, int x1, int y1, int stride, int offset) {
    for (int y = y0 + offset; y < y1; y += stride) {
      const std::uint16_t* valid = filtered.ptr<std::uint16_t>(y);
      for (int x = x0 + offset; x < x1; x += stride) {
        if (valid[x] != 0) pixels.emplace_back(x, y);
      }
    }
  };
  for (const ImageGaussian& quad : *gaussians) {
    const size_t first = pixels.size();
    first_pixel.push_back(first);
    // The centre is x0 + (size - 1) / 2, exactly representable.
    const int x0 = static_cast<int>(std::lround(quad.center.x() - 0.5 * (quad.size - 1)));
    const int y0 = static_cast<int>(std::lround(quad.center.y() - 0.5 * (quad.size - 1)));
    const int x1 = std::min(depth.cols, x0 + quad.size);
    const int y1 = std::min(depth.rows, y0 + quad.size);
    if (votes_per_side > 0 && quad.size > votes_per_side) {
      const int stride = (quad.size + votes_per_side - 1) / votes_per_side;
      add_pixels(x0, y0, x1, y1, stride, stride / 2);
      if (pixels.size() > first) continue;
    }
    add_pixels(x0, y0, x1, y1, 1, 0);
  }
  first_pixel.push_back(pixels.size());
  std::vector<std::uint8_t> labels;
  forest.Labels(depth, pixels, &labels);

  QuadLabelStats stats;
  stats.pixels_classified = static_cast<std::int64_t>(pixels.size());
  for (size_t q = 0; q < gaussians->size(); ++q) {
    std::array<int, kForestLabels> votes{};
    for (size_t i = first_pixel[q]; i < first_pixel[q + 1]; ++i) ++votes[labels[i]];
    // max_element returns the first maximum: ties to the lower label.
    ImageGaussian& quad = (*gaussians)[q];
    quad.label =
        static_cast<std::uint8_t>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    if (quad.label != 0) ++stats.hand_quads;
  }
  return stats;
}

}  // namespace handloop::tracker

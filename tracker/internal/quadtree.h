// The quadtree of ComputeDepthGaussians (tracker/depth_gaussians.h). Row of roots by
// row of roots, over the columns from the first to the last root that may hold valid
// pixels: a min / max pyramid built bottom-up in one pass per level (long rows, so the
// loops vectorize), then each such root walked top-down; a leaf's count and sum come
// from its own pixels. So a pixel is read a few times at most however deep the tree
// goes, and rows of roots known to be empty cost nothing.
#ifndef HANDLOOP_TRACKER_INTERNAL_QUADTREE_H_
#define HANDLOOP_TRACKER_INTERNAL_QUADTREE_H_

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace handloop::tracker::internal {

struct QuadLeaf {
  int x0;  // top-left pixel
  int y0;
  int size;                 // side, pixels
  int valid_pixels;         // non-zero pixels inside the image
  std::uint32_t depth_sum;  // sum of the valid pixels, mm
};

struct QuadtreeOptions {
  int max_size = 16;   // root side, a power of two in [1, 256] (sums fit 32 bits)
  int min_size = 1;    // a power of two in [1, max_size]
  int max_range = 20;  // a quad with all pixels valid and max - min <= this is a leaf
};

class Quadtree {
 public:
  // Cuts `depth` (CV_16UC1, 0 = invalid, values < 32768) into leaves, appended to
  // `leaves` in root raster order, then Z order (top-left, top-right, bottom-left,
  // bottom-right) within a root. Root quads tile the image from (0, 0); the pixels of
  // an edge root outside the image count as invalid. A quad is a leaf when all its
  // pixels are valid and its depth range is <= max_range, or when its side is
  // min_size; leaves without valid pixels are dropped.
  // `occupied`: one flag per root in raster order, 0 when the root is known to hold no
  // valid pixel (it is then skipped unread); empty = every root may hold some.
  // Options and sizes are not checked here. Returns the number of quads visited
  // (leaves, splits and dropped quads). The buffers are kept between calls.
  std::int64_t Build(const cv::Mat& depth, const std::vector<std::uint8_t>& occupied,
                     const QuadtreeOptions& options, std::vector<QuadLeaf>* leaves);

 private:
  void LoadBand(const cv::Mat& depth, int x0, int y0, int width);
  void BuildPyramid(int width);
  void Visit(int level, int x, int y, std::vector<QuadLeaf>* leaves);

  int root_size_ = 0;
  int top_level_ = 0;
  int min_level_ = 0;
  int max_range_ = 0;
  int band_x0_ = 0;  // the current band's top-left pixel
  int band_y0_ = 0;
  std::int64_t visited_ = 0;
  // The current band's pixel rows, relative to band_x0_; each reads zeros past the
  // image (from padded_ or zeros_).
  std::vector<const std::uint16_t*> rows_;
  std::vector<std::uint16_t> padded_;  // the band, when its last root leaves the image
  std::vector<std::uint16_t> zeros_;   // a row of zeros, for rows below the image
  // min_[j], max_[j]: the band's quads of side 2^j, rows of level_width_[j]; min 0 when
  // any pixel is invalid, max 0 when none is valid. j >= 1.
  std::vector<std::vector<std::uint16_t>> min_;
  std::vector<std::vector<std::uint16_t>> max_;
  std::vector<int> level_width_;
};

}  // namespace handloop::tracker::internal

#endif  // HANDLOOP_TRACKER_INTERNAL_QUADTREE_H_

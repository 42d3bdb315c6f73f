#include "tracker/internal/quadtree.h"

#include <algorithm>
#include <cstring>

namespace handloop::tracker::internal {
namespace {

int Log2(int power_of_two) {
  int log = 0;
  while ((1 << log) < power_of_two) ++log;
  return log;
}

// out_min[x] = min of the 2 x 2 block at column 2x of the rows min_a, min_b; out_max
// the same for max. Separate plain loops so that they vectorize.
void ReduceRows(const std::uint16_t* min_a, const std::uint16_t* min_b, const std::uint16_t* max_a,
                const std::uint16_t* max_b, int width, std::uint16_t* __restrict out_min,
                std::uint16_t* __restrict out_max) {
  for (int x = 0; x < width; ++x) {
    out_min[x] = std::min(std::min(min_a[2 * x], min_a[2 * x + 1]),
                          std::min(min_b[2 * x], min_b[2 * x + 1]));
  }
  for (int x = 0; x < width; ++x) {
    out_max[x] = std::max(std::max(max_a[2 * x], max_a[2 * x + 1]),
                          std::max(max_b[2 * x], max_b[2 * x + 1]));
  }
}

}  // namespace

std::int64_t Quadtree::Build(const cv::Mat& depth, const std::vector<std::uint8_t>& occupied,
                             const QuadtreeOptions& options, std::vector<QuadLeaf>* leaves) {
  root_size_ = options.max_size;
  top_level_ = Log2(root_size_);
  min_level_ = Log2(options.min_size);
  max_range_ = options.max_range;
  visited_ = 0;
  const int roots_x = (depth.cols + root_size_ - 1) / root_size_;
  const int roots_y = (depth.rows + root_size_ - 1) / root_size_;
  rows_.resize(root_size_);
  zeros_.assign(static_cast<std::size_t>(roots_x) * root_size_, 0);
  min_.resize(top_level_ + 1);
  max_.resize(top_level_ + 1);
  level_width_.resize(top_level_ + 1);

  for (int ry = 0; ry < roots_y; ++ry) {
    // The band: the roots from the first to the last that may hold valid pixels.
    int first = 0, last = roots_x - 1;
    if (!occupied.empty()) {
      const std::uint8_t* flags = occupied.data() + static_cast<std::size_t>(ry) * roots_x;
      while (first < roots_x && flags[first] == 0) ++first;
      if (first == roots_x) continue;
      while (flags[last] == 0) --last;
    }
    const int width = (last - first + 1) * root_size_;
    LoadBand(depth, first * root_size_, ry * root_size_, width);
    BuildPyramid(width);
    for (int rx = first; rx <= last; ++rx) {
      if (!occupied.empty() && occupied[static_cast<std::size_t>(ry) * roots_x + rx] == 0) {
        continue;
      }
      if (top_level_ == 0) {  // 1-pixel roots: no pyramid
        ++visited_;
        const std::uint16_t depth = rows_[0][rx - first];
        if (depth != 0) leaves->push_back({rx, ry, 1, 1, depth});
      } else {
        Visit(top_level_, rx - first, 0, leaves);
      }
    }
  }
  return visited_;
}

void Quadtree::LoadBand(const cv::Mat& depth, int x0, int y0, int width) {
  band_x0_ = x0;
  band_y0_ = y0;
  const int height = std::min(root_size_, depth.rows - y0);
  const int inside = std::min(width, depth.cols - x0);
  if (inside == width) {
    // Read the image in place; rows below it read zeros.
    for (int y = 0; y < root_size_; ++y) {
      rows_[y] = y < height ? depth.ptr<std::uint16_t>(y0 + y) + x0 : zeros_.data();
    }
    return;
  }
  // The last root leaves the image: copy the band into a zero-padded buffer.
  padded_.assign(static_cast<std::size_t>(root_size_) * width, 0);
  for (int y = 0; y < root_size_; ++y) {
    std::uint16_t* row = padded_.data() + static_cast<std::size_t>(y) * width;
    if (y < height) std::copy_n(depth.ptr<std::uint16_t>(y0 + y) + x0, inside, row);
    rows_[y] = row;
  }
}

void Quadtree::BuildPyramid(int width) {
  // Level 1 from the pixels, each further level from the one below. 0 is the smallest
  // depth, so an invalid pixel makes the min 0 and leaves the max alone.
  for (int j = 1; j <= top_level_; ++j) {
    const int level_width = width >> j;
    const int below_width = 2 * level_width;
    level_width_[j] = level_width;
    const std::size_t nodes = static_cast<std::size_t>(level_width) * (root_size_ >> j);
    if (min_[j].size() < nodes) {
      min_[j].resize(nodes);
      max_[j].resize(nodes);
    }
    for (int y = 0; y < (root_size_ >> j); ++y) {
      std::uint16_t* out_min = min_[j].data() + static_cast<std::size_t>(y) * level_width;
      std::uint16_t* out_max = max_[j].data() + static_cast<std::size_t>(y) * level_width;
      if (j == 1) {
        ReduceRows(rows_[2 * y], rows_[2 * y + 1], rows_[2 * y], rows_[2 * y + 1], level_width,
                   out_min, out_max);
      } else {
        const std::size_t a = static_cast<std::size_t>(2 * y) * below_width;
        const std::size_t b = a + below_width;
        ReduceRows(min_[j - 1].data() + a, min_[j - 1].data() + b, max_[j - 1].data() + a,
                   max_[j - 1].data() + b, level_width, out_min, out_max);
      }
    }
  }
}

void Quadtree::Visit(int level, int x, int y, std::vector<QuadLeaf>* leaves) {
  ++visited_;
  const int size = 1 << level;
  const std::size_t i = static_cast<std::size_t>(y) * level_width_[level] + x;
  const std::uint32_t min = min_[level][i], max = max_[level][i];
  if (max == 0) return;  // no valid pixel: nothing to represent
  if (level == min_level_ || (min != 0 && max - min <= static_cast<std::uint32_t>(max_range_))) {
    // Padding pixels are zeros, so count and sum hold the pixels inside the image.
    int count = 0;
    std::uint32_t sum = 0;
    for (int row = y * size; row < (y + 1) * size; ++row) {
      const std::uint16_t* pixel = rows_[row] + x * size;
      for (int k = 0; k < size; ++k) {
        count += pixel[k] != 0;
        sum += pixel[k];
      }
    }
    leaves->push_back({band_x0_ + x * size, band_y0_ + y * size, size, count, sum});
    return;
  }
  if (level == 1) {
    // The four pixels are leaves of their own (min_level_ is 0 here): no calls.
    visited_ += 4;
    for (int row = 2 * y; row < 2 * y + 2; ++row) {
      for (int column = 2 * x; column < 2 * x + 2; ++column) {
        const std::uint16_t depth = rows_[row][column];
        if (depth != 0) leaves->push_back({band_x0_ + column, band_y0_ + row, 1, 1, depth});
      }
    }
    return;
  }
  Visit(level - 1, 2 * x, 2 * y, leaves);
  Visit(level - 1, 2 * x + 1, 2 * y, leaves);
  Visit(level - 1, 2 * x, 2 * y + 1, leaves);
  Visit(level - 1, 2 * x + 1, 2 * y + 1, leaves);
}

}  // namespace handloop::tracker::internal

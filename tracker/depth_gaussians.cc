#include "tracker/depth_gaussians.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tracker/internal/quadtree.h"

namespace handloop::tracker {
namespace {

// The first DepthSense status code: depths from here on are not measurements.
constexpr double kFirstDepthSenseCode = 32001.0;
// Sums of a root quad's depths must fit 32 bits: 256^2 * 32000 < 2^32.
constexpr int kMaxQuadSize = 256;

bool IsPowerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

// 600 rather than std::to_string's 600.000000.
std::string Str(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

[[noreturn]] void Fail(const std::string& message) {
  throw std::invalid_argument("ComputeDepthGaussians: " + message);
}

void CheckDepth(const cv::Mat& depth) {
  if (depth.empty()) Fail("the depth image is empty");
  if (depth.dims != 2) Fail("the depth image must be 2-D, got " + std::to_string(depth.dims));
  if (depth.type() != CV_16UC1) {
    Fail("the depth image must be CV_16UC1 (millimetres), got " + cv::typeToString(depth.type()));
  }
}

void CheckConfig(const DepthGaussiansConfig& config) {
  if (!(config.near_mm > 0.0)) Fail("near_mm must be > 0, got " + Str(config.near_mm));
  if (!(config.far_mm > config.near_mm)) {
    Fail("far_mm (" + Str(config.far_mm) + ") must be > near_mm (" + Str(config.near_mm) + ")");
  }
  if (!(config.far_mm < kFirstDepthSenseCode)) {
    Fail("far_mm must be < 32001 (the DepthSense status codes), got " + Str(config.far_mm));
  }
  if (config.median_kernel != 1 && config.median_kernel != 3 && config.median_kernel != 5) {
    Fail("median_kernel must be 1 (no filter), 3 or 5 (cv::medianBlur on 16-bit depth), got " +
         std::to_string(config.median_kernel));
  }
  if (!(config.max_depth_range_mm >= 0.0) || !std::isfinite(config.max_depth_range_mm)) {
    Fail("max_depth_range_mm must be finite and >= 0, got " + Str(config.max_depth_range_mm));
  }
  if (!IsPowerOfTwo(config.max_quad_size) || config.max_quad_size > kMaxQuadSize) {
    Fail("max_quad_size must be a power of two in [1, 256], got " +
         std::to_string(config.max_quad_size));
  }
  if (!IsPowerOfTwo(config.min_quad_size) || config.min_quad_size > config.max_quad_size) {
    Fail("min_quad_size must be a power of two in [1, max_quad_size = " +
         std::to_string(config.max_quad_size) + "], got " + std::to_string(config.min_quad_size));
  }
}

// dst = src where lo <= src <= hi, else 0; occupied (one flag per root quad of side
// `root`, raster order, zeroed by the caller) marks the roots with a pixel kept.
// `band_any` is scratch.
void MaskVolume(const cv::Mat& src, std::uint16_t lo, std::uint16_t hi, int root, cv::Mat* dst,
                std::vector<std::uint16_t>* band_any, std::vector<std::uint8_t>* occupied) {
  const int width = src.cols, roots_x = (width + root - 1) / root;
  const std::uint16_t span = hi - lo;
  band_any->assign(width, 0);
  std::uint16_t* __restrict any = band_any->data();
  for (int y = 0; y < src.rows; ++y) {
    const std::uint16_t* in = src.ptr<std::uint16_t>(y);
    std::uint16_t* __restrict out = dst->ptr<std::uint16_t>(y);
    // One unsigned compare: in - lo wraps to a large value below lo. `any` ORs the
    // band's rows, so the roots are flagged once per band.
    for (int x = 0; x < width; ++x) {
      out[x] = static_cast<std::uint16_t>(in[x] - lo) <= span ? in[x] : 0;
      any[x] |= out[x];
    }
    if ((y + 1) % root != 0 && y + 1 != src.rows) continue;
    std::uint8_t* flags = occupied->data() + static_cast<std::size_t>(y / root) * roots_x;
    for (int rx = 0; rx < roots_x; ++rx) {
      const int x0 = rx * root, x1 = std::min(width, x0 + root);
      std::uint16_t root_any = 0;
      for (int x = x0; x < x1; ++x) root_any |= any[x];
      flags[rx] = root_any != 0;
    }
    std::fill_n(any, width, 0);
  }
}

// filtered = the median of in_volume where in_volume is valid, else 0. The median is
// only taken around occupied roots: one cv::medianBlur per row of roots over the
// occupied roots' columns plus a margin of kernel / 2, which holds every window of
// those pixels, so the result is the same as a median over the whole image.
void MedianWhereValid(const cv::Mat& in_volume, int kernel, int root,
                      const std::vector<std::uint8_t>& occupied, cv::Mat* buffer,
                      cv::Mat* filtered) {
  const int width = in_volume.cols, height = in_volume.rows, margin = kernel / 2;
  const int roots_x = (width + root - 1) / root, roots_y = (height + root - 1) / root;
  filtered->create(in_volume.size(), CV_16UC1);
  // One buffer for every band: medianBlur writes into a header of the band's size.
  buffer->create(std::min(height, root + 2 * margin), width, CV_16UC1);
  for (int ry = 0; ry < roots_y; ++ry) {
    const std::uint8_t* flags = occupied.data() + static_cast<std::size_t>(ry) * roots_x;
    const int first = static_cast<int>(std::find(flags, flags + roots_x, 1) - flags);
    const int y0 = ry * root, y1 = std::min(height, y0 + root);
    if (first == roots_x) {
      for (int y = y0; y < y1; ++y) std::fill_n(filtered->ptr<std::uint16_t>(y), width, 0);
      continue;
    }
    int last = roots_x - 1;
    while (flags[last] == 0) --last;
    const int x0 = first * root, x1 = std::min(width, (last + 1) * root);
    const cv::Rect window(std::max(0, x0 - margin), std::max(0, y0 - margin),
                          std::min(width, x1 + margin) - std::max(0, x0 - margin),
                          std::min(height, y1 + margin) - std::max(0, y0 - margin));
    cv::Mat median = (*buffer)(cv::Rect(0, 0, window.width, window.height));
    cv::medianBlur(in_volume(window), median, kernel);
    for (int y = y0; y < y1; ++y) {
      const std::uint16_t* valid = in_volume.ptr<std::uint16_t>(y);
      const std::uint16_t* med = median.ptr<std::uint16_t>(y - window.y) - window.x;
      std::uint16_t* __restrict out = filtered->ptr<std::uint16_t>(y);
      std::fill_n(out, x0, 0);
      std::fill_n(out + x1, width - x1, 0);
      // A mask, not a conditional load, so that the loop vectorizes.
      for (int x = x0; x < x1; ++x) out[x] = med[x] & (valid[x] != 0 ? 0xFFFF : 0);
    }
  }
}

}  // namespace

struct DepthGaussiansBuilder::Workspace {
  cv::Mat in_volume;  // the depth in the volume, 0 elsewhere
  cv::Mat band;       // a band's median
  std::vector<std::uint16_t> band_any;
  std::vector<std::uint8_t> occupied;
  std::vector<internal::QuadLeaf> leaves;
  internal::Quadtree quadtree;
};

DepthGaussiansBuilder::DepthGaussiansBuilder(const DepthGaussiansConfig& config)
    : config_(config), workspace_(std::make_unique<Workspace>()) {
  CheckConfig(config_);
}

DepthGaussiansBuilder::~DepthGaussiansBuilder() = default;
DepthGaussiansBuilder::DepthGaussiansBuilder(DepthGaussiansBuilder&&) noexcept = default;
DepthGaussiansBuilder& DepthGaussiansBuilder::operator=(DepthGaussiansBuilder&&) noexcept = default;

void DepthGaussiansBuilder::Compute(const cv::Mat& depth_16u, DepthGaussians* out) {
  CheckDepth(depth_16u);
  // A depth in out->filtered's own buffer must not be overwritten while it is read.
  if (out->filtered.datastart == depth_16u.datastart) out->filtered.release();
  Workspace& work = *workspace_;
  DepthGaussiansStats& stats = out->stats;
  stats = DepthGaussiansStats();

  // Integer bounds of the volume; 0 is never inside since near_mm > 0.
  const auto lo = static_cast<std::uint16_t>(std::ceil(config_.near_mm));
  const auto hi = static_cast<std::uint16_t>(std::floor(config_.far_mm));
  const int root = config_.max_quad_size;
  const int roots_x = (depth_16u.cols + root - 1) / root;
  const int roots_y = (depth_16u.rows + root - 1) / root;
  work.occupied.assign(static_cast<std::size_t>(roots_x) * roots_y, 0);
  if (config_.median_kernel > 1) {
    work.in_volume.create(depth_16u.size(), CV_16UC1);
    MaskVolume(depth_16u, lo, hi, root, &work.in_volume, &work.band_any, &work.occupied);
    stats.pixels_in_volume = cv::countNonZero(work.in_volume);
    MedianWhereValid(work.in_volume, config_.median_kernel, root, work.occupied, &work.band,
                     &out->filtered);
  } else {
    out->filtered.create(depth_16u.size(), CV_16UC1);
    MaskVolume(depth_16u, lo, hi, root, &out->filtered, &work.band_any, &work.occupied);
    stats.pixels_in_volume = cv::countNonZero(out->filtered);
  }

  internal::QuadtreeOptions options;
  options.max_size = root;
  options.min_size = config_.min_quad_size;
  // Depths are whole millimetres: range <= epsilon iff range <= floor(epsilon).
  options.max_range = static_cast<int>(std::min(std::floor(config_.max_depth_range_mm), 65535.0));
  work.leaves.clear();
  // The filter only removes pixels, so the roots empty before it are empty after.
  stats.quads_visited = work.quadtree.Build(out->filtered, work.occupied, options, &work.leaves);

  out->gaussians.clear();
  out->gaussians.reserve(work.leaves.size());
  for (const internal::QuadLeaf& leaf : work.leaves) {
    ImageGaussian gaussian;
    const double half = 0.5 * (leaf.size - 1);
    gaussian.center = Eigen::Vector2d(leaf.x0 + half, leaf.y0 + half);
    gaussian.sigma = leaf.size / std::sqrt(2.0);
    gaussian.depth = static_cast<double>(leaf.depth_sum) / leaf.valid_pixels;
    gaussian.size = leaf.size;
    gaussian.valid_pixels = leaf.valid_pixels;
    out->gaussians.push_back(gaussian);
    stats.pixels_used += leaf.valid_pixels;  // every valid pixel is in one leaf
  }
  stats.median_removed = stats.pixels_in_volume - stats.pixels_used;
  stats.leaves = static_cast<std::int64_t>(out->gaussians.size());
}

DepthGaussians ComputeDepthGaussians(const cv::Mat& depth_16u, const DepthGaussiansConfig& config) {
  DepthGaussiansBuilder builder(config);
  DepthGaussians result;
  builder.Compute(depth_16u, &result);
  return result;
}

}  // namespace handloop::tracker

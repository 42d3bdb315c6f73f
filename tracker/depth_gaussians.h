// The input depth as a mixture of 2D Gaussians (paper section 3.1): the depth in the
// working volume, median filtered against flying pixels, cut into quads of
// homogeneous depth by a quadtree; each leaf a unit-weight 2D Gaussian at the quad's
// centre with sigma = side / sqrt(2) and the mean depth of its valid pixels.
//
// The steps, in order:
//  1. Volume: a pixel is valid when near_mm <= depth <= far_mm. 0 (no measurement) is
//     never valid, and far_mm < 32001 keeps the DepthSense codes 32001 (low
//     confidence) and 32002 (saturated) out of the volume.
//  2. Median: cv::medianBlur over the in-volume image, invalid pixels as 0, then every
//     pixel that was invalid before the filter is set back to invalid. So the filter
//     never invents depth in holes or around the silhouette (no dilation), and a valid
//     pixel is dropped only when most of its window is invalid: isolated flying pixels,
//     1-pixel spurs and the tips of convex corners; a straight silhouette keeps every
//     pixel. Counting invalid pixels as the nearest depth biases a silhouette pixel
//     toward the nearest of its valid neighbours, which snaps the flying pixels between
//     a hand and a background behind it onto the hand instead of keeping their mixed
//     depths (which would only make more, smaller quads).
//  3. Quadtree: root quads of max_quad_size tile the image from (0, 0); the pixels of
//     an edge root outside the image are invalid. A quad is a leaf when all its pixels
//     are valid and max - min <= max_depth_range_mm (the paper's epsilon_c), or when
//     its side is min_quad_size; otherwise it splits into four. Leaves without valid
//     pixels are dropped. So only leaves of min_quad_size can hold invalid pixels.
//
// Quad sizes. max_quad_size 16: at 400 mm (Senz3D, fx 224.5) a 16-pixel quad spans
// 29 mm and its Gaussian has sigma 11 px (20 mm), about a quarter of a palm. On the
// default open hand at 400 mm (senz3d profile, tools/bench BM_Quadtree) 9 roots stay
// whole and 32 gives exactly the same leaves; a larger root only pays off closer to
// the camera, where its Gaussian would be wider than a finger is long.
// min_quad_size 1: the paper splits until the depth is homogeneous, with no minimum,
// and single-pixel leaves are exact: no depths mixed across a finger's edge, no leaf
// centred off its pixels, no leaf holding an invalid pixel. On that frame:
// 659 leaves (352 single pixels holding 6% of the 5756 hand pixels) against 487 with
// min_quad_size 2, whose 387 2 x 2 leaves hold 3 valid pixels on average. The 1-pixel
// leaves have little overlap mass (sigma 0.7 px), so an energy that finds them too
// costly can cull them by overlap rather than lose the silhouette's exact shape here.
//
// Cost (tools/bench BM_Quadtree): one vectorized pass for the volume that also flags
// the root quads holding valid pixels; the median only around flagged roots; a min /
// max pyramid per row of roots over the flagged span; a walk down the flagged roots.
// Use DepthGaussiansBuilder per frame: it keeps its buffers.
#ifndef HANDLOOP_TRACKER_DEPTH_GAUSSIANS_H_
#define HANDLOOP_TRACKER_DEPTH_GAUSSIANS_H_

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

namespace handloop::tracker {

struct DepthGaussiansConfig {
  double near_mm = 150.0;  // working volume, 0 < near < far < 32001
  double far_mm = 600.0;
  int median_kernel = 3;             // 1 (none), 3 or 5 (cv::medianBlur's limit for 16-bit)
  double max_depth_range_mm = 20.0;  // epsilon_c >= 0: a quad splits while its range is larger
  int max_quad_size = 16;            // the root quads' side, pixels: a power of two <= 256
  int min_quad_size = 1;             // quads of this side never split: a power of two <= max
};

struct ImageGaussian {
  Eigen::Vector2d center;  // pixels (pixel centres at integer coordinates): x0 + (size-1)/2
  double sigma;            // pixels, size / sqrt(2)
  double depth;            // mm, mean z of the quad's valid pixels
  int size;                // quad side, pixels
  int valid_pixels;        // valid pixels in the quad (size^2 unless size == min_quad_size)
  std::uint8_t label = 0;  // part label (0 until the forest labels quads, issue 6)
};

// Deterministic work counters of one call.
struct DepthGaussiansStats {
  std::int64_t pixels_in_volume = 0;  // input pixels in [near, far]
  std::int64_t median_removed = 0;    // of those, dropped by the median filter
  std::int64_t pixels_used = 0;       // valid pixels after the filter: all inside leaves
  std::int64_t quads_visited = 0;     // quadtree nodes looked at (leaves, splits, dropped)
  std::int64_t leaves = 0;            // == gaussians.size()
};

struct DepthGaussians {
  // Leaves in root raster order, then Z order (top-left, top-right, bottom-left,
  // bottom-right) within each root.
  std::vector<ImageGaussian> gaussians;
  cv::Mat filtered;  // CV_16U: the depth used (in-volume, median filtered), 0 = not used
  DepthGaussiansStats stats;
};

// Throws std::invalid_argument naming the problem for a depth that is empty or not
// CV_16UC1 (any size; a region of a larger image is fine), or a config outside the
// ranges above. Deterministic: the same input gives bitwise the same output. No shared
// state: safe to call from several threads.
DepthGaussians ComputeDepthGaussians(const cv::Mat& depth_16u, const DepthGaussiansConfig& config);

// The same, frame after frame, without per-frame allocations once the buffers have
// grown (allocating a frame-sized image costs more than the whole computation when the
// allocator hands back fresh pages). Not thread-safe: one builder per thread. A
// moved-from builder may only be destroyed or assigned to.
class DepthGaussiansBuilder {
 public:
  // Throws std::invalid_argument for a config outside the ranges above.
  explicit DepthGaussiansBuilder(const DepthGaussiansConfig& config);
  ~DepthGaussiansBuilder();
  DepthGaussiansBuilder(DepthGaussiansBuilder&&) noexcept;
  DepthGaussiansBuilder& operator=(DepthGaussiansBuilder&&) noexcept;

  // Bitwise the result of ComputeDepthGaussians(depth_16u, config()), written into
  // *out reusing its storage: out->filtered is overwritten in place when it already
  // has the frame's size and type, so clone it to keep a previous frame's (passing
  // out->filtered itself as the depth is fine). Throws std::invalid_argument for a
  // depth that is empty or not CV_16UC1.
  void Compute(const cv::Mat& depth_16u, DepthGaussians* out);

  const DepthGaussiansConfig& config() const { return config_; }

 private:
  struct Workspace;
  DepthGaussiansConfig config_;
  std::unique_ptr<Workspace> workspace_;
};

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_DEPTH_GAUSSIANS_H_

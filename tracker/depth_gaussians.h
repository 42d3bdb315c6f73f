// The input depth as a mixture of 2D Gaussians (paper section 3.1): the depth in the
// working volume, median filtered against flying pixels, cut into quads of
// homogeneous depth by a quadtree; each leaf a unit-weight 2D Gaussian at the quad's
// centre with sigma = side / sqrt(2) and the mean depth of its valid pixels.
#ifndef HANDLOOP_TRACKER_DEPTH_GAUSSIANS_H_
#define HANDLOOP_TRACKER_DEPTH_GAUSSIANS_H_

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace handloop::tracker {

struct DepthGaussiansConfig {
  double near_mm = 150.0;         // working volume: depths outside [near, far] are ignored
  double far_mm = 600.0;
  int median_kernel = 3;          // median filter size (odd; 1 = none)
  double max_depth_range_mm = 20.0;  // epsilon_c: a quad splits while its range is larger
  int max_quad_size = 16;         // the root quads' side, pixels (a power of two)
  int min_quad_size = 1;          // quads of this side never split further
};

struct ImageGaussian {
  Eigen::Vector2d center;  // pixels (pixel centres at integer coordinates)
  double sigma;            // pixels
  double depth;            // mm, mean z of the quad's valid pixels
  int size;                // quad side, pixels
  int valid_pixels;        // valid pixels in the quad
  std::uint8_t label = 0;  // part label (0 until the forest labels quads, issue 6)
};

struct DepthGaussians {
  std::vector<ImageGaussian> gaussians;
  cv::Mat filtered;  // CV_16U: the depth used (in-volume, median filtered), 0 = not used
};

// Throws std::invalid_argument for a depth that is not CV_16U or a bad config.
DepthGaussians ComputeDepthGaussians(const cv::Mat& depth_16u, const DepthGaussiansConfig& config);

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_DEPTH_GAUSSIANS_H_

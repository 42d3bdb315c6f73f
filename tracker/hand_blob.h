// Finding the hand in the working volume without any prior: the nearest large blob
// of depth-connected pixels. Initialization and recovery start from it.
#ifndef HANDLOOP_TRACKER_HAND_BLOB_H_
#define HANDLOOP_TRACKER_HAND_BLOB_H_

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

#include "tracker/camera.h"

namespace handloop::tracker {

struct HandBlob {
  int pixels = 0;
  double mean_depth_mm = 0.0;
  Eigen::Vector3d centroid;      // camera frame, mm: mean of the back-projected pixels
  Eigen::Vector2d image_centre;  // pixels
  double image_angle = 0.0;      // rad: the blob's principal axis in the image, atan2(y, x)
  double elongation = 1.0;       // ratio of the principal spreads, >= 1
};

// Pixels are connected when 8-neighbours and within max_step_mm in depth. Returns the
// blob of at least min_pixels pixels with the smallest mean depth, or nothing.
// filtered: CV_16U depth, 0 = no data (DepthGaussians::filtered). Deterministic.
// Throws std::invalid_argument for an image that is not CV_16UC1.
std::optional<HandBlob> FindNearestBlob(const cv::Mat& filtered, const CameraIntrinsics& intrinsics,
                                        int min_pixels, double max_step_mm = 25.0);

}  // namespace handloop::tracker

#endif  // HANDLOOP_TRACKER_HAND_BLOB_H_

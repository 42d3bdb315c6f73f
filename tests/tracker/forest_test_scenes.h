// Test helper: synthetic depth scenes for the decision forest's tests. A flat bar whose
// parts lie along its length: what is where depends only on the geometry around a
// pixel, in millimetres, so the depth-invariant features see it the same at any
// distance.
#ifndef HANDLOOP_TESTS_TRACKER_FOREST_TEST_SCENES_H_
#define HANDLOOP_TESTS_TRACKER_FOREST_TEST_SCENES_H_

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>

#include "tracker/decision_forest.h"

namespace handloop::tracker::testing {

// 320 x 240, no measurement anywhere.
inline ForestImage EmptyForestImage() {
  return {cv::Mat(240, 320, CV_16UC1, cv::Scalar(0)), cv::Mat(240, 320, CV_8UC1, cv::Scalar(0)),
          cv::Mat()};
}

inline double PixelsPerMm(double depth_mm) { return 224.5 / depth_mm; }

// A 90 x 24 mm bar at `depth_mm` centred on (centre_x, centre_y), cut into `parts`
// equal parts along its length, labels 1..parts from the left; returns its half
// height in pixels.
inline int DrawBar(ForestImage* image, double depth_mm, int centre_x, int centre_y, int parts) {
  const double px_per_mm = PixelsPerMm(depth_mm);
  const int half_width = static_cast<int>(std::lround(45 * px_per_mm));
  const int half_height = static_cast<int>(std::lround(12 * px_per_mm));
  for (int y = centre_y - half_height; y <= centre_y + half_height; ++y) {
    for (int x = centre_x - half_width; x <= centre_x + half_width; ++x) {
      if (x < 0 || y < 0 || x >= image->depth.cols || y >= image->depth.rows) continue;
      image->depth.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(depth_mm);
      const double along = (x - (centre_x - half_width)) / (2.0 * half_width + 1);
      image->labels.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(1 + parts * along);
    }
  }
  return half_height;
}

}  // namespace handloop::tracker::testing

#endif  // HANDLOOP_TESTS_TRACKER_FOREST_TEST_SCENES_H_

#include "sim/internal/tof_returns.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

namespace handloop::sim::internal {
namespace {

// A depth image of rectangles (two objects, some depth steps, misses around and
// between them), as a render's depth and object ids.
void RandomScene(std::mt19937& random, cv::Mat* depth_mm, cv::Mat* ids) {
  *depth_mm = cv::Mat::zeros(30, 41, CV_32F);
  *ids = cv::Mat::zeros(30, 41, CV_8U);
  std::uniform_int_distribution<int> x(0, 40), y(0, 29), object(1, 2);
  std::uniform_real_distribution<float> depth(300.f, 340.f);
  for (int k = 0; k < 6; ++k) {
    const int x0 = x(random), y0 = y(random);
    const cv::Rect box(x0, y0, std::min(1 + x(random) / 3, 41 - x0),
                       std::min(1 + y(random) / 3, 30 - y0));
    (*depth_mm)(box).setTo(depth(random));
    (*ids)(box).setTo(object(random));
  }
}

// The marker that keeps each row's keys and compares only near non-zero keys marks
// exactly what the reference marks, row by row, whatever the order of the rows.
TEST(EdgeMarkerTest, MarksWhatMarkEdgePixelsMarks) {
  std::mt19937 random(3);
  EdgeMarker marker;
  int marked_total = 0;
  for (int scene = 0; scene < 40; ++scene) {
    cv::Mat depth_mm, ids;
    RandomScene(random, &depth_mm, &ids);
    marker.Reset(&depth_mm, &ids);  // forgets the last scene's keys
    std::vector<int> rows(depth_mm.rows);
    for (int y = 0; y < depth_mm.rows; ++y) rows[y] = scene % 2 == 0 ? y : depth_mm.rows - 1 - y;
    for (const float step_mm : {5.f, 20.f}) {
      for (const int y : rows) {
        std::vector<std::uint8_t> expected(depth_mm.cols, 7), actual(depth_mm.cols, 7);
        const int n = MarkEdgePixels(depth_mm, ids, y, step_mm, expected.data());
        EXPECT_EQ(marker.MarkRow(y, step_mm, actual.data()), n)
            << "scene " << scene << " row " << y;
        EXPECT_EQ(actual, expected) << "scene " << scene << " row " << y;
        marked_total += n;
      }
    }
  }
  EXPECT_GT(marked_total, 0);
}

}  // namespace
}  // namespace handloop::sim::internal

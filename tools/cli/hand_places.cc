#include "tools/cli/hand_places.h"

#include <algorithm>
#include <cstdint>

namespace handloop::cli {

HandPlace PlaceOf(const cv::Mat& labels, int x, int y) {
  const int part = labels.at<std::uint8_t>(y, x);
  HandPlace place = HandPlace::kInterior;
  for (int ny = std::max(0, y - 1); ny <= std::min(labels.rows - 1, y + 1); ++ny) {
    for (int nx = std::max(0, x - 1); nx <= std::min(labels.cols - 1, x + 1); ++nx) {
      const int other = labels.at<std::uint8_t>(ny, nx);
      if (other == 0) return HandPlace::kOutline;  // the outline wins over a border
      if (other != part) place = HandPlace::kPartBorder;
    }
  }
  return place;
}

}  // namespace handloop::cli

#include "tools/cli/hand_places.h"

#include <gtest/gtest.h>

namespace handloop::cli {
namespace {

TEST(HandPlacesTest, OutlineBeatsBorderBeatsInteriorOverTheEightNeighbours) {
  // Part 1 on the left, part 2 on the right, background in the bottom-right corner.
  // clang-format off
  const cv::Mat labels = (cv::Mat_<std::uint8_t>(5, 5) <<
      1, 1, 1, 2, 2,
      1, 1, 1, 2, 2,
      1, 1, 1, 2, 2,
      1, 1, 1, 2, 0,
      1, 1, 1, 2, 2);
  // clang-format on
  EXPECT_EQ(PlaceOf(labels, 1, 1), HandPlace::kInterior);
  EXPECT_EQ(PlaceOf(labels, 2, 1), HandPlace::kPartBorder);  // 2 to its right
  EXPECT_EQ(PlaceOf(labels, 3, 1), HandPlace::kPartBorder);  // 1 to its left
  EXPECT_EQ(PlaceOf(labels, 3, 2), HandPlace::kOutline);     // 0 diagonally, 1 beside
  EXPECT_EQ(PlaceOf(labels, 4, 4), HandPlace::kOutline);     // 0 above
}

TEST(HandPlacesTest, NeighboursOutsideTheImageDoNotCount) {
  const cv::Mat labels(3, 3, CV_8UC1, cv::Scalar(4));
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 3; ++x) EXPECT_EQ(PlaceOf(labels, x, y), HandPlace::kInterior);
  }
}

}  // namespace
}  // namespace handloop::cli

// Where a hand pixel lies in its truth labels, for eval-forest's accuracy by place.
#ifndef HANDLOOP_TOOLS_CLI_HAND_PLACES_H_
#define HANDLOOP_TOOLS_CLI_HAND_PLACES_H_

#include <opencv2/core.hpp>

namespace handloop::cli {

enum class HandPlace { kInterior, kPartBorder, kOutline };
inline constexpr int kHandPlaces = 3;

// labels: CV_8UC1 part labels (0 = not hand); (x, y) a hand pixel (label 1-12). On the
// outline when one of its 8 neighbours is not hand, else at a part border when one is
// another part, else inside its part. Neighbours outside the image do not count: a
// hand pixel on the image's edge is judged by those inside.
HandPlace PlaceOf(const cv::Mat& labels, int x, int y);

}  // namespace handloop::cli

#endif  // HANDLOOP_TOOLS_CLI_HAND_PLACES_H_

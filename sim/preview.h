// A colour image a person can look at: Lambert-shaded surfaces in part colours.
#ifndef HANDLOOP_SIM_PREVIEW_H_
#define HANDLOOP_SIM_PREVIEW_H_

#include <opencv2/core.hpp>

#include "sim/render.h"

namespace handloop::sim {

// Needs a frame rendered with depth, labels, object_ids and normals. Hand pixels take
// their part colour (PartColorBgr), other surfaces grey, misses black; all shaded by
// a light at the camera. Returns CV_8UC3 (BGR).
cv::Mat MakePreview(const RenderedFrame& frame);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_PREVIEW_H_

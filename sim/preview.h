// A colour image a person can look at: Lambert-shaded surfaces in part colours.
#ifndef HANDLOOP_SIM_PREVIEW_H_
#define HANDLOOP_SIM_PREVIEW_H_

#include <opencv2/core.hpp>

#include "sim/render.h"
#include "sim/tof_sensor.h"

namespace handloop::sim {

// Needs a frame rendered with labels, object_ids and cos_incidence. Hand pixels take
// their part colour (PartColorBgr), other surfaces grey, misses black; all shaded by
// a light at the camera. Returns CV_8UC3 (BGR).
cv::Mat MakePreview(const RenderedFrame& frame);

// CV_16U depth colour-mapped (turbo) from near_mm (red) to far_mm (blue); pixels
// without a measurement (0 or a DepthSense code) black. Returns CV_8UC3 (BGR).
cv::Mat ColorizeDepth(const cv::Mat& depth_16u, double near_mm, double far_mm);

// What the sensor did per pixel: valid pixels grey by amplitude (log scale), dropped
// ones coloured by reason: low confidence red, saturated magenta, out of range blue,
// burst yellow; no return black. Returns CV_8UC3 (BGR).
cv::Mat MakeStatusImage(const SensorFrame& frame);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_PREVIEW_H_

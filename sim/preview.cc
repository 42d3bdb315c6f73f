#include "sim/preview.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "sim/hand_skeleton.h"

namespace handloop::sim {

cv::Mat MakePreview(const RenderedFrame& frame) {
  if (frame.labels.empty() || frame.object_ids.empty() || frame.cos_incidence.empty()) {
    throw std::logic_error("MakePreview needs labels, object ids and cos_incidence");
  }
  cv::Mat preview(frame.labels.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int v = 0; v < preview.rows; ++v) {
    const auto* labels = frame.labels.ptr<std::uint8_t>(v);
    const auto* objects = frame.object_ids.ptr<std::uint8_t>(v);
    const auto* cosines = frame.cos_incidence.ptr<float>(v);
    auto* out = preview.ptr<cv::Vec3b>(v);
    for (int u = 0; u < preview.cols; ++u) {
      if (objects[u] == kObjectNone) continue;
      // Some ambient light keeps grazing surfaces visible.
      const double shade = 0.3 + 0.7 * cosines[u];
      const auto color = objects[u] == kObjectHand ? PartColorBgr(labels[u])
                                                   : std::array<std::uint8_t, 3>{150, 150, 150};
      for (int c = 0; c < 3; ++c) out[u][c] = cv::saturate_cast<std::uint8_t>(color[c] * shade);
    }
  }
  return preview;
}

cv::Mat ColorizeDepth(const cv::Mat& depth_16u, double near_mm, double far_mm) {
  CV_Assert(depth_16u.type() == CV_16U && far_mm > near_mm);
  cv::Mat scaled;
  // 0 at near_mm, 255 at far_mm; turbo runs from blue to red, so invert it.
  depth_16u.convertTo(scaled, CV_8U, -255.0 / (far_mm - near_mm),
                      255.0 * far_mm / (far_mm - near_mm));
  cv::Mat colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_TURBO);
  const cv::Mat invalid = (depth_16u == 0) | (depth_16u >= kDepthSenseLowConfidence);
  colour.setTo(cv::Scalar(0, 0, 0), invalid);
  return colour;
}

cv::Mat MakeStatusImage(const SensorFrame& frame) {
  CV_Assert(frame.status.type() == CV_8U && frame.amplitude.type() == CV_32F);
  cv::Mat image(frame.status.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int v = 0; v < image.rows; ++v) {
    const auto* status = frame.status.ptr<std::uint8_t>(v);
    const auto* amplitude = frame.amplitude.ptr<float>(v);
    auto* out = image.ptr<cv::Vec3b>(v);
    for (int u = 0; u < image.cols; ++u) {
      switch (status[u]) {
        case kPixelValid: {
          // Amplitude 0.01 .. 1 over grey 40 .. 255.
          const double level =
              std::clamp((std::log10(std::max(amplitude[u], 1e-6f)) + 2.0) / 2.0, 0.0, 1.0);
          const auto grey = cv::saturate_cast<std::uint8_t>(40 + 215 * level);
          out[u] = cv::Vec3b(grey, grey, grey);
          break;
        }
        case kPixelLowConfidence:
          out[u] = cv::Vec3b(0, 0, 255);
          break;
        case kPixelSaturated:
          out[u] = cv::Vec3b(255, 0, 255);
          break;
        case kPixelOutOfRange:
          out[u] = cv::Vec3b(255, 0, 0);
          break;
        case kPixelBurst:
          out[u] = cv::Vec3b(0, 255, 255);
          break;
        default:
          break;
      }
    }
  }
  return image;
}

}  // namespace handloop::sim

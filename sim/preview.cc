#include "sim/preview.h"

#include <cmath>
#include <stdexcept>

#include "sim/hand_skeleton.h"

namespace handloop::sim {

cv::Mat MakePreview(const RenderedFrame& frame) {
  if (frame.labels.empty() || frame.object_ids.empty() || frame.incidence.empty()) {
    throw std::logic_error("MakePreview needs labels, object ids and normals");
  }
  cv::Mat preview(frame.labels.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int v = 0; v < preview.rows; ++v) {
    const auto* labels = frame.labels.ptr<std::uint8_t>(v);
    const auto* objects = frame.object_ids.ptr<std::uint8_t>(v);
    const auto* incidence = frame.incidence.ptr<float>(v);
    auto* out = preview.ptr<cv::Vec3b>(v);
    for (int u = 0; u < preview.cols; ++u) {
      if (objects[u] == kObjectNone) continue;
      // Some ambient light keeps grazing surfaces visible.
      const double shade = 0.3 + 0.7 * std::cos(incidence[u]);
      const auto color = objects[u] == kObjectHand ? PartColorBgr(labels[u])
                                                   : std::array<std::uint8_t, 3>{150, 150, 150};
      for (int c = 0; c < 3; ++c) out[u][c] = cv::saturate_cast<std::uint8_t>(color[c] * shade);
    }
  }
  return preview;
}

}  // namespace handloop::sim

// The decision forest's depth feature (decision_forest.h), one definition for training
// and inference so both compute bit for bit the same responses.
#ifndef HANDLOOP_TRACKER_INTERNAL_FOREST_FEATURE_H_
#define HANDLOOP_TRACKER_INTERNAL_FOREST_FEATURE_H_

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace handloop::tracker::internal {

// A CV_16UC1 depth image (mm) seen through the working volume [min_mm, max_mm]: a
// pixel outside the image or outside the volume reads `background`, one without a
// measurement (0) reads `hole`; Feature() clamps its probes to far_clamp behind the
// pixel when far_clamp > 0.
struct DepthView {
  const std::uint16_t* data = nullptr;
  std::ptrdiff_t step = 0;  // elements per row
  int cols = 0, rows = 0;
  float min_mm = 0, max_mm = 0, background = 0;
  float hole = 0;       // what a pixel without a measurement (0) in the image reads
  float far_clamp = 0;  // mm behind the pixel a probe reads at most; 0: no clamp

  DepthView(const cv::Mat& depth, float min, float max, float bg)
      : DepthView(depth, min, max, bg, bg) {}
  DepthView(const cv::Mat& depth, float min, float max, float bg, float no_measurement,
            float clamp = 0)
      : data(depth.ptr<std::uint16_t>()),
        step(static_cast<std::ptrdiff_t>(depth.step1())),
        cols(depth.cols),
        rows(depth.rows),
        min_mm(min),
        max_mm(max),
        background(bg),
        hole(no_measurement),
        far_clamp(clamp) {}

  // In the image and the working volume: a pixel the forest labels.
  bool Foreground(int x, int y) const {
    if (static_cast<unsigned>(x) >= static_cast<unsigned>(cols) ||
        static_cast<unsigned>(y) >= static_cast<unsigned>(rows)) {
      return false;
    }
    const float z = data[y * step + x];
    return !(z < min_mm || z > max_mm);
  }

  float At(int x, int y) const {
    if (static_cast<unsigned>(x) >= static_cast<unsigned>(cols) ||
        static_cast<unsigned>(y) >= static_cast<unsigned>(rows)) {
      return background;
    }
    const float z = data[y * step + x];
    return z == 0 ? hole : z < min_mm || z > max_mm ? background : z;
  }

  // Rounds to the nearest pixel, halves away from zero: trunc(t + copysign(0.5, t)) in
  // float (inline; std::lrint is a libm call unless -fno-math-errno, 4 a node).
  static int Round(float t) { return static_cast<int>(t + std::copysign(0.5f, t)); }

  // f = D(x + Round(u / d)) - D(x + Round(v / d)), d = D(x) = `depth` and `inverse` =
  // 1 / d as the caller has them, each probe at most d + far_clamp when far_clamp > 0.
  float Feature(int x, int y, float depth, float inverse, const float u[2],
                const float v[2]) const {
    int o[4];
    ProbeOffsets(inverse, u, v, o);
    float a = At(x + o[0], y + o[1]);
    float b = At(x + o[2], y + o[3]);
    if (far_clamp > 0) {
      const float cap = depth + far_clamp;
      a = std::min(a, cap);
      b = std::min(b, cap);
    }
    return a - b;
  }

  // The probes' pixel offsets (Round(u * inverse), Round(v * inverse)) into o[0..3];
  // u, v adjacent (u[0], u[1], v[0], v[1]): with SSE2 the four roundings are one vector
  // of the same IEEE operations, so the same offsets.
  static void ProbeOffsets(float inverse, const float u[2], const float v[2], int o[4]) {
#if defined(__SSE2__)
    if (v == u + 2) {
      const __m128 t = _mm_mul_ps(_mm_loadu_ps(u), _mm_set1_ps(inverse));
      const __m128 half =
          _mm_or_ps(_mm_and_ps(t, _mm_set1_ps(-0.0f)), _mm_set1_ps(0.5f));  // copysign
      alignas(16) std::int32_t rounded[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(rounded), _mm_cvttps_epi32(_mm_add_ps(t, half)));
      std::copy(rounded, rounded + 4, o);
      return;
    }
#endif
    o[0] = Round(u[0] * inverse);
    o[1] = Round(u[1] * inverse);
    o[2] = Round(v[0] * inverse);
    o[3] = Round(v[1] * inverse);
  }
};

// The context feature of a second-stage node (decision_forest.h, auto-context): the
// first stage's labels at the two probes of a depth feature's offsets, as indicators of
// one part: f = [L(x + Round(u / d)) == part] - [L(x + Round(v / d)) == part], in
// {-1, 0, 1}. `label_at(x, y)` is the first stage's label of a pixel, 0 off the
// foreground and outside the image.
template <typename LabelAt>
float ContextFeature(int x, int y, float inverse, const float u[2], const float v[2], int part,
                     const LabelAt& label_at) {
  int o[4];
  DepthView::ProbeOffsets(inverse, u, v, o);
  const int a = label_at(x + o[0], y + o[1]) == part ? 1 : 0;
  const int b = label_at(x + o[2], y + o[3]) == part ? 1 : 0;
  return static_cast<float>(a - b);
}

// A first-stage label image (CV_8UC1) read as ContextFeature's label_at: 0 outside.
struct LabelView {
  const std::uint8_t* data = nullptr;
  std::ptrdiff_t step = 0;
  int cols = 0, rows = 0;

  LabelView() = default;
  explicit LabelView(const cv::Mat& labels)
      : data(labels.ptr<std::uint8_t>()),
        step(static_cast<std::ptrdiff_t>(labels.step1())),
        cols(labels.cols),
        rows(labels.rows) {}
  int operator()(int x, int y) const {
    if (static_cast<unsigned>(x) >= static_cast<unsigned>(cols) ||
        static_cast<unsigned>(y) >= static_cast<unsigned>(rows)) {
      return 0;
    }
    return data[y * step + x];
  }
};

}  // namespace handloop::tracker::internal

#endif  // HANDLOOP_TRACKER_INTERNAL_FOREST_FEATURE_H_

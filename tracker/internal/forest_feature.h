// The decision forest's depth feature (decision_forest.h), one definition for training
// and inference so both compute bit for bit the same responses.
#ifndef HANDLOOP_TRACKER_INTERNAL_FOREST_FEATURE_H_
#define HANDLOOP_TRACKER_INTERNAL_FOREST_FEATURE_H_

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
// measurement (0) reads `hole`.
struct DepthView {
  const std::uint16_t* data = nullptr;
  std::ptrdiff_t step = 0;  // elements per row
  int cols = 0, rows = 0;
  float min_mm = 0, max_mm = 0, background = 0;
  float hole = 0;  // what a pixel without a measurement (0) in the image reads

  DepthView(const cv::Mat& depth, float min, float max, float bg)
      : DepthView(depth, min, max, bg, bg) {}
  DepthView(const cv::Mat& depth, float min, float max, float bg, float no_measurement)
      : data(depth.ptr<std::uint16_t>()),
        step(static_cast<std::ptrdiff_t>(depth.step1())),
        cols(depth.cols),
        rows(depth.rows),
        min_mm(min),
        max_mm(max),
        background(bg),
        hole(no_measurement) {}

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

  // f = D(x + Round(u / d)) - D(x + Round(v / d)), d = D(x) given as `inverse` = 1 / d;
  // u, v adjacent (u[0], u[1], v[0], v[1]): with SSE2 the four roundings are one
  // vector of the same IEEE operations, so the same responses.
  float Feature(int x, int y, float inverse, const float u[2], const float v[2]) const {
#if defined(__SSE2__)
    if (v == u + 2) {
      const __m128 t = _mm_mul_ps(_mm_loadu_ps(u), _mm_set1_ps(inverse));
      const __m128 half =
          _mm_or_ps(_mm_and_ps(t, _mm_set1_ps(-0.0f)), _mm_set1_ps(0.5f));  // copysign
      alignas(16) std::int32_t o[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(o), _mm_cvttps_epi32(_mm_add_ps(t, half)));
      return At(x + o[0], y + o[1]) - At(x + o[2], y + o[3]);
    }
#endif
    const float a = At(x + Round(u[0] * inverse), y + Round(u[1] * inverse));
    const float b = At(x + Round(v[0] * inverse), y + Round(v[1] * inverse));
    return a - b;
  }
};

}  // namespace handloop::tracker::internal

#endif  // HANDLOOP_TRACKER_INTERNAL_FOREST_FEATURE_H_

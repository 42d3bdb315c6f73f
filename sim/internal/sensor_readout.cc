#include "sim/internal/sensor_readout.h"

#include <emmintrin.h>

#include <algorithm>
#include <cstring>

#include "sim/tof_sensor.h"

namespace handloop::sim::internal {
namespace {

// Quantized depth before the range checks: step * trunc(clamp(z / step + 0.5)), the
// half-up rounding of the renderer's depth_16u for every z that can be valid.
constexpr float kLowestScaled = -1.f;
constexpr float kHighestScaled = 1e6f;

}  // namespace

void ReadOutRowScalar(const ReadoutRules& rules, const float* z, const float* amplitude,
                      const float* measured_z, const float* measured_amplitude, int width,
                      std::uint16_t* depth, float* amplitude_out, std::uint8_t* status) {
  const float inverse_step = 1.f / static_cast<float>(rules.step_mm);
  for (int x = 0; x < width; ++x) {
    const float scaled =
        std::min(std::max(measured_z[x] * inverse_step + 0.5f, kLowestScaled), kHighestScaled);
    const std::int32_t quantized = static_cast<std::int32_t>(scaled) * rules.step_mm;
    const bool returned = amplitude[x] > 0.f && z[x] > 0.f;
    std::uint8_t s =
        quantized > rules.far_limit_mm || quantized < 1 ? kPixelOutOfRange : kPixelValid;
    if (measured_amplitude[x] < rules.min_amplitude) s = kPixelLowConfidence;
    if (z[x] < rules.saturation_mm) s = kPixelSaturated;
    if (!returned) s = kPixelNoReturn;
    status[x] = s;
    // As SSE's max: the second operand unless the first is greater.
    amplitude_out[x] = returned && measured_amplitude[x] > 0.f ? measured_amplitude[x] : 0.f;
    depth[x] = s == kPixelValid       ? static_cast<std::uint16_t>(quantized)
               : s == kPixelSaturated ? rules.saturated_code
                                      : rules.low_confidence_code;
  }
}

void ReadOutRow(const ReadoutRules& rules, const float* z, const float* amplitude,
                const float* measured_z, const float* measured_amplitude, int width,
                std::uint16_t* depth, float* amplitude_out, std::uint8_t* status) {
  const __m128 inverse_step = _mm_set1_ps(1.f / static_cast<float>(rules.step_mm));
  const __m128 step = _mm_set1_ps(static_cast<float>(rules.step_mm));
  const __m128 half = _mm_set1_ps(0.5f), lowest = _mm_set1_ps(kLowestScaled),
               highest = _mm_set1_ps(kHighestScaled), zero = _mm_setzero_ps();
  const __m128 min_amplitude = _mm_set1_ps(rules.min_amplitude);
  const __m128 saturation = _mm_set1_ps(rules.saturation_mm);
  // Quantized values are integers below 2^24 times the step: exact in float.
  const __m128 far_limit = _mm_set1_ps(static_cast<float>(rules.far_limit_mm));
  const __m128 one = _mm_set1_ps(1.f);
  const __m128i status_out_of_range = _mm_set1_epi32(kPixelOutOfRange);
  const __m128i status_low = _mm_set1_epi32(kPixelLowConfidence);
  const __m128i status_saturated = _mm_set1_epi32(kPixelSaturated);
  const __m128i status_no_return = _mm_set1_epi32(kPixelNoReturn);
  const __m128i low_code = _mm_set1_epi32(rules.low_confidence_code);
  const __m128i saturated_code = _mm_set1_epi32(rules.saturated_code);
  const __m128i bias = _mm_set1_epi32(32768);  // for a signed pack of unsigned 16 bits
  const auto select = [](__m128i mask, __m128i a, __m128i b) {  // mask ? a : b
    return _mm_or_si128(_mm_and_si128(mask, a), _mm_andnot_si128(mask, b));
  };
  int x = 0;
  for (; x + 4 <= width; x += 4) {
    const __m128 scaled = _mm_min_ps(
        _mm_max_ps(_mm_add_ps(_mm_mul_ps(_mm_loadu_ps(measured_z + x), inverse_step), half),
                   lowest),
        highest);
    const __m128i truncated = _mm_cvttps_epi32(scaled);
    const __m128 quantized = _mm_mul_ps(_mm_cvtepi32_ps(truncated), step);
    const __m128 z4 = _mm_loadu_ps(z + x);
    const __m128 measured = _mm_loadu_ps(measured_amplitude + x);
    const __m128 returned =
        _mm_and_ps(_mm_cmpgt_ps(_mm_loadu_ps(amplitude + x), zero), _mm_cmpgt_ps(z4, zero));
    const __m128 out_of_range =
        _mm_or_ps(_mm_cmpgt_ps(quantized, far_limit), _mm_cmplt_ps(quantized, one));
    __m128i s = _mm_and_si128(_mm_castps_si128(out_of_range), status_out_of_range);
    s = select(_mm_castps_si128(_mm_cmplt_ps(measured, min_amplitude)), status_low, s);
    const __m128i saturated = _mm_castps_si128(_mm_cmplt_ps(z4, saturation));
    s = select(saturated, status_saturated, s);
    s = select(_mm_castps_si128(returned), s, status_no_return);
    const __m128i valid = _mm_cmpeq_epi32(s, _mm_setzero_si128());
    const __m128i is_saturated = _mm_cmpeq_epi32(s, status_saturated);
    const __m128i value =
        select(valid, _mm_cvttps_epi32(quantized), select(is_saturated, saturated_code, low_code));
    // Unsigned 16-bit through the signed pack: shift into range, pack, shift back.
    const __m128i packed =
        _mm_xor_si128(_mm_packs_epi32(_mm_sub_epi32(value, bias), _mm_setzero_si128()),
                      _mm_set1_epi16(static_cast<short>(0x8000)));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(depth + x), packed);
    const __m128i bytes = _mm_packus_epi16(_mm_packs_epi32(s, s), _mm_setzero_si128());
    const int four = _mm_cvtsi128_si32(bytes);
    std::memcpy(status + x, &four, 4);
    _mm_storeu_ps(amplitude_out + x, _mm_and_ps(returned, _mm_max_ps(measured, zero)));
  }
  ReadOutRowScalar(rules, z + x, amplitude + x, measured_z + x, measured_amplitude + x, width - x,
                   depth + x, amplitude_out + x, status + x);
}

void ReturnSpan(const float* z, const float* amplitude, int* begin, int* end) {
  const __m128 zero = _mm_setzero_ps();
  const auto returns4 = [&](int x) {  // bit k: pixel x + k has a return
    return _mm_movemask_ps(_mm_and_ps(_mm_cmpgt_ps(_mm_loadu_ps(amplitude + x), zero),
                                      _mm_cmpgt_ps(_mm_loadu_ps(z + x), zero)));
  };
  const auto returned = [&](int x) { return amplitude[x] > 0.f && z[x] > 0.f; };
  int b = *begin, e = *end;
  while (b + 4 <= e && returns4(b) == 0) b += 4;
  while (b < e && !returned(b)) ++b;
  while (e - 4 >= b && returns4(e - 4) == 0) e -= 4;
  while (e > b && !returned(e - 1)) --e;
  *begin = b;
  *end = e;
}

}  // namespace handloop::sim::internal

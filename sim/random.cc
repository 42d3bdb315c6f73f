#include "sim/random.h"

#include <Random123/philox.h>

#include <cmath>
#include <vector>

namespace handloop::sim {

std::array<std::uint32_t, 4> RandomBits(std::uint64_t seed, RandomStream stream,
                                        std::uint32_t frame, std::uint32_t index,
                                        std::uint32_t sub_index) {
  const r123::Philox4x32::key_type key = {
      {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
  const r123::Philox4x32::ctr_type counter = {
      {index, frame, static_cast<std::uint32_t>(stream), sub_index}};
  const r123::Philox4x32::ctr_type bits = r123::Philox4x32()(counter, key);
  return {bits[0], bits[1], bits[2], bits[3]};
}

void RandomBitsRun(std::uint64_t seed, RandomStream stream, std::uint32_t frame,
                   std::uint32_t first_index, int count, std::uint32_t* words) {
  const r123::Philox4x32::key_type key = {
      {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
  const r123::Philox4x32 philox;
  for (int i = 0; i < count; ++i) {
    const r123::Philox4x32::ctr_type counter = {{first_index + static_cast<std::uint32_t>(i), frame,
                                                 static_cast<std::uint32_t>(stream), 0}};
    const r123::Philox4x32::ctr_type bits = philox(counter, key);
    for (int k = 0; k < 4; ++k) words[4 * i + k] = bits[k];
  }
}

double InverseNormalCdf(double p) {
  // Acklam's rational approximation (relative error 1.15e-9) ...
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x;
  if (p < kLow || p > 1.0 - kLow) {
    const double q = std::sqrt(-2.0 * std::log(p < kLow ? p : 1.0 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    if (p > 1.0 - kLow) x = -x;
  } else {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  // ... refined by one Halley step on the exact CDF.
  const double error = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = error * std::sqrt(2.0 * M_PI) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

double StandardNormalFromBits(std::uint32_t bits) {
  return InverseNormalCdf(UniformFromBits(bits));
}

const float* StandardNormal16BitTable() {
  static const std::vector<float> table = [] {
    std::vector<float> values(65536);
    for (int i = 0; i < 65536; ++i) {
      values[i] = static_cast<float>(InverseNormalCdf((i + 0.5) / 65536.0));
    }
    return values;
  }();
  return table.data();
}

float StandardNormalFrom16Bits(std::uint16_t bits) { return StandardNormal16BitTable()[bits]; }

}  // namespace handloop::sim

#include "sim/random.h"

#include <Random123/philox.h>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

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

namespace {

#if defined(__x86_64__)
// 32 x 32 -> 64-bit products of eight lanes: the low and high halves.
__attribute__((target("avx2"))) inline void MulHiLo8(__m256i a, __m256i m, __m256i* lo,
                                                     __m256i* hi) {
  const __m256i low_mask = _mm256_set1_epi64x(0xFFFFFFFFLL);
  const __m256i even = _mm256_mul_epu32(a, m);
  const __m256i odd = _mm256_mul_epu32(_mm256_srli_epi64(a, 32), m);
  *lo = _mm256_or_si256(_mm256_and_si256(even, low_mask), _mm256_slli_epi64(odd, 32));
  *hi = _mm256_or_si256(_mm256_srli_epi64(even, 32), _mm256_andnot_si256(low_mask, odd));
}

// Philox4x32-10 (Random123's philox.h) of the eight counters (index + lane, c1, c2,
// 0), lanes 0 .. 7, in AVX2: words out[4 * lane + k].
__attribute__((target("avx2"))) void Philox8Lanes(std::uint32_t index, std::uint32_t c1_word,
                                                  std::uint32_t c2_word, std::uint32_t key0,
                                                  std::uint32_t key1, std::uint32_t* out) {
  const __m256i m0 = _mm256_set1_epi32(static_cast<int>(PHILOX_M4x32_0));
  const __m256i m1 = _mm256_set1_epi32(static_cast<int>(PHILOX_M4x32_1));
  __m256i c0 = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(index)),
                                _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  __m256i c1 = _mm256_set1_epi32(static_cast<int>(c1_word));
  __m256i c2 = _mm256_set1_epi32(static_cast<int>(c2_word));
  __m256i c3 = _mm256_setzero_si256();
  for (int round = 0; round < 10; ++round) {
    __m256i lo0, hi0, lo1, hi1;
    MulHiLo8(c0, m0, &lo0, &hi0);
    MulHiLo8(c2, m1, &lo1, &hi1);
    c0 = _mm256_xor_si256(_mm256_xor_si256(hi1, c1), _mm256_set1_epi32(static_cast<int>(key0)));
    c1 = lo1;
    c2 = _mm256_xor_si256(_mm256_xor_si256(hi0, c3), _mm256_set1_epi32(static_cast<int>(key1)));
    c3 = lo0;
    key0 += PHILOX_W32_0;
    key1 += PHILOX_W32_1;
  }
  // Per 128-bit half, four lanes of four words to four draws of four words.
  const __m256i t0 = _mm256_unpacklo_epi32(c0, c1), t1 = _mm256_unpacklo_epi32(c2, c3);
  const __m256i t2 = _mm256_unpackhi_epi32(c0, c1), t3 = _mm256_unpackhi_epi32(c2, c3);
  const __m256i d0 = _mm256_unpacklo_epi64(t0, t1);  // draws 0 and 4
  const __m256i d1 = _mm256_unpackhi_epi64(t0, t1);  // 1 and 5
  const __m256i d2 = _mm256_unpacklo_epi64(t2, t3);  // 2 and 6
  const __m256i d3 = _mm256_unpackhi_epi64(t2, t3);  // 3 and 7
  auto* words = reinterpret_cast<__m256i*>(out);
  _mm256_storeu_si256(words + 0, _mm256_permute2x128_si256(d0, d1, 0x20));
  _mm256_storeu_si256(words + 1, _mm256_permute2x128_si256(d2, d3, 0x20));
  _mm256_storeu_si256(words + 2, _mm256_permute2x128_si256(d0, d1, 0x31));
  _mm256_storeu_si256(words + 3, _mm256_permute2x128_si256(d2, d3, 0x31));
}

bool HasAvx2() {
  static const bool has = [] {
    __builtin_cpu_init();  // in case this runs before libgcc's own initialization
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has;
}
#endif  // __x86_64__

}  // namespace

void RandomBitsRun(std::uint64_t seed, RandomStream stream, std::uint32_t frame,
                   std::uint32_t first_index, int count, std::uint32_t* words) {
  const std::uint32_t key0 = static_cast<std::uint32_t>(seed);
  const std::uint32_t key1 = static_cast<std::uint32_t>(seed >> 32);
  // Eight draws at a time in AVX2 where the CPU has it: the scalar rounds' bits
  // (integer arithmetic, the index wrapping alike).
  int i = 0;
#if defined(__x86_64__)
  if (HasAvx2()) {
    for (; i + 8 <= count; i += 8) {
      Philox8Lanes(first_index + static_cast<std::uint32_t>(i), frame,
                   static_cast<std::uint32_t>(stream), key0, key1, words + 4 * i);
    }
  }
#endif
  const r123::Philox4x32::key_type key = {{key0, key1}};
  const r123::Philox4x32 philox;
  for (; i < count; ++i) {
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

// Four doubles as one GCC/Clang vector (an AVX register), for the AVX2 build of the pair
// loops (simd_target.h): they take four items a step where the baseline takes two.
// Every operation is the Vec2 one (vec2.h) lane by lane, so each lane's result has the
// same bits; the loops then add the two halves to their Vec2 sums in the baseline's
// order. Only for similarity_pairs_avx2.cc's region of target("avx2") functions.
#ifndef HANDLOOP_TRACKER_INTERNAL_VEC4_H_
#define HANDLOOP_TRACKER_INTERNAL_VEC4_H_

#include <cstdint>
#include <cstring>

#include "tracker/internal/vec2.h"

// In namespace avx2, as everything of that build (simd_target.h).
namespace handloop::tracker::internal::avx2 {

// The Vec2 overloads beside the Vec4 ones below (which would hide them in avx2).
using internal::Abs;
using internal::Equal;
using internal::ExpNonPositive;
using internal::Less;
using internal::LessEqual;
using internal::Max;
using internal::Min;
using internal::Opaque;
using internal::Select;

using Vec4 = double __attribute__((vector_size(32)));
using Mask4 = std::int64_t __attribute__((vector_size(32)));

inline Vec4 Broadcast4(double value) { return Vec4{value, value, value, value}; }

inline Vec4 Load4(const double* p) {
  Vec4 v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}
inline void Store4(double* p, Vec4 v) { std::memcpy(p, &v, sizeof(v)); }

// A Vec2's lanes twice: a broadcast pair (the loops' constants) as four lanes.
inline Vec4 Wide(Vec2 v) { return __builtin_shufflevector(v, v, 0, 1, 0, 1); }

// Lanes 0-1 and 2-3.
inline Vec2 Low(Vec4 v) { return __builtin_shufflevector(v, v, 0, 1); }
inline Vec2 High(Vec4 v) { return __builtin_shufflevector(v, v, 2, 3); }
inline Mask2 Low(Mask4 m) { return __builtin_shufflevector(m, m, 0, 1); }
inline Mask2 High(Mask4 m) { return __builtin_shufflevector(m, m, 2, 3); }

// As Opaque(Mask2): keeps mask arithmetic in vector registers.
inline Mask4 Opaque(Mask4 mask) {
  asm("" : "+x"(mask));
  return mask;
}
inline Mask4 Less(Vec4 a, Vec4 b) { return Opaque(a < b); }
inline Mask4 LessEqual(Vec4 a, Vec4 b) { return Opaque(a <= b); }
inline Mask4 Equal(Vec4 a, Vec4 b) { return Opaque(a == b); }

inline Vec4 Select(Mask4 mask, Vec4 value) { return Vec4(mask & Mask4(value)); }
inline Vec4 Abs(Vec4 v) { return Vec4(Mask4(v) & INT64_MAX); }
inline Vec4 Min(Vec4 a, Vec4 b) { return a < b ? a : b; }
inline Vec4 Max(Vec4 a, Vec4 b) { return a < b ? b : a; }

// ExpNonPositive(Vec2)'s operations on four lanes.
inline Vec4 ExpNonPositive(Vec4 x) {
  constexpr double kScale = 92.332482616893658071;
  constexpr double kStepHigh = 6.93147180369123816490e-01 / 64.0;
  constexpr double kStepLow = 1.90821492927058770002e-10 / 64.0;
  constexpr double kRound = 6755399441055744.0;
  const Vec4 shifted = x * kScale + kRound;
  const Vec4 k = shifted - kRound;
  const Vec4 r = (x - k * kStepHigh) - k * kStepLow;
  const Mask4 bits = Mask4(shifted);
  const Vec4 table{kExp2Table[bits[0] & 63], kExp2Table[bits[1] & 63], kExp2Table[bits[2] & 63],
                   kExp2Table[bits[3] & 63]};
  using Unsigned4 = std::uint64_t __attribute__((vector_size(32)));
  const Mask4 two_to_m = Mask4((Unsigned4(bits) >> 6) << 52) + Mask4(Broadcast4(1.0));
  const Vec4 r2 = r * r;
  const Vec4 low = 1.0 + r;
  const Vec4 high = 0.5 + r * (1.0 / 6.0) + r2 * ((1.0 / 24.0) + r * (1.0 / 120.0));
  return (table * Vec4(two_to_m)) * (low + r2 * high);
}

}  // namespace handloop::tracker::internal::avx2

#endif  // HANDLOOP_TRACKER_INTERNAL_VEC4_H_

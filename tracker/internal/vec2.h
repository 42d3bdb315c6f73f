// Two doubles as one GCC/Clang vector (an SSE2 register on baseline x86-64, NEON on
// arm64), for the energy's pair loops. Every operation is IEEE per
// lane, with no reassociation, so results are bitwise reproducible for a given
// binary; the compiler does not vectorize plain loops of reductions without
// -ffast-math, hence explicit vectors.
#ifndef HANDLOOP_TRACKER_INTERNAL_VEC2_H_
#define HANDLOOP_TRACKER_INTERNAL_VEC2_H_

#include <cstdint>
#include <cstring>

namespace handloop::tracker::internal {

using Vec2 = double __attribute__((vector_size(16)));
using Mask2 = std::int64_t __attribute__((vector_size(16)));  // lanes all ones or zero

inline Vec2 Broadcast(double value) { return Vec2{value, value}; }

// Exponents are clamped here before ExpNonPositive: beyond it a pair adds < 1e-304 of a
// full overlap (only reached with an infinite cutoff), and no lane overflows.
inline constexpr double kMaxExponent = 700.0;

// Unaligned load of p[0..1].
inline Vec2 Load(const double* p) {
  Vec2 v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

// Unaligned store to p[0..1].
inline void Store(double* p, Vec2 v) { std::memcpy(p, &v, sizeof(v)); }

// Comparisons as lane masks, through an empty asm that hides that each lane is 0 or
// -1: GCC 12 otherwise turns & of such masks, and Select, into scalar code (a cmov
// and a move per lane).
inline Mask2 Opaque(Mask2 mask) {
#if defined(__x86_64__) || defined(__i386__)
  asm("" : "+x"(mask));
#elif defined(__aarch64__)
  asm("" : "+w"(mask));
#endif
  return mask;
}
inline Mask2 Less(Vec2 a, Vec2 b) { return Opaque(a < b); }
inline Mask2 LessEqual(Vec2 a, Vec2 b) { return Opaque(a <= b); }
inline Mask2 Equal(Vec2 a, Vec2 b) { return Opaque(a == b); }

inline Vec2 Select(Mask2 mask, Vec2 value) { return Vec2(mask & Mask2(value)); }
inline Vec2 Abs(Vec2 v) { return Vec2(Mask2(v) & Mask2{INT64_MAX, INT64_MAX}); }
inline Vec2 Min(Vec2 a, Vec2 b) { return a < b ? a : b; }
inline Vec2 Max(Vec2 a, Vec2 b) { return a < b ? b : a; }

// Lanes summed in a fixed order.
inline double Sum(Vec2 v) { return v[0] + v[1]; }
inline std::int64_t CountSet(Mask2 mask) { return -(mask[0] + mask[1]); }

// 2^(j / 64), j = 0..63, correctly rounded.
inline constexpr double kExp2Table[64] = {1.0,
                                          1.0108892860517005,
                                          1.0218971486541166,
                                          1.0330248790212284,
                                          1.0442737824274138,
                                          1.0556451783605572,
                                          1.0671404006768237,
                                          1.0787607977571199,
                                          1.0905077326652577,
                                          1.102382583307841,
                                          1.1143867425958924,
                                          1.1265216186082418,
                                          1.1387886347566916,
                                          1.1511892299529827,
                                          1.1637248587775775,
                                          1.1763969916502812,
                                          1.189207115002721,
                                          1.202156731452703,
                                          1.215247359980469,
                                          1.22848053610687,
                                          1.241857812073484,
                                          1.255380757024691,
                                          1.2690509571917332,
                                          1.2828700160787783,
                                          1.2968395546510096,
                                          1.3109612115247644,
                                          1.3252366431597413,
                                          1.339667524053303,
                                          1.3542555469368927,
                                          1.3690024229745905,
                                          1.383909881963832,
                                          1.3989796725383112,
                                          1.4142135623730951,
                                          1.42961333839197,
                                          1.4451808069770467,
                                          1.460917794180647,
                                          1.4768261459394993,
                                          1.4929077282912648,
                                          1.5091644275934228,
                                          1.5255981507445384,
                                          1.5422108254079407,
                                          1.559004400237837,
                                          1.5759808451078865,
                                          1.593142151342267,
                                          1.6104903319492543,
                                          1.6280274218573478,
                                          1.645755478153965,
                                          1.6636765803267364,
                                          1.681792830507429,
                                          1.7001063537185235,
                                          1.718619298122478,
                                          1.7373338352737062,
                                          1.7562521603732995,
                                          1.7753764925265212,
                                          1.7947090750031072,
                                          1.8142521755003989,
                                          1.8340080864093424,
                                          1.8539791250833855,
                                          1.8741676341103,
                                          1.8945759815869656,
                                          1.9152065613971474,
                                          1.9360617934922943,
                                          1.9571441241754002,
                                          1.978456026387951};

// exp(x) for x in [-700, 0] (callers clamp), within 2 ulp of std::exp: x = (64 m + j)
// ln 2 / 64 + r with |r| <= ln 2 / 128 (Cody-Waite), exp(x) = 2^m 2^(j/64) exp(r), exp(r)
// by Taylor to r^5 (truncation below 4e-17). Short dependency chains, as the pair loops
// are latency bound.
inline Vec2 ExpNonPositive(Vec2 x) {
  constexpr double kScale = 92.332482616893658071;  // 64 / ln 2
  // ln 2 / 64 in two parts; the high part has 32 bits, so k times it is exact.
  constexpr double kStepHigh = 6.93147180369123816490e-01 / 64.0;
  constexpr double kStepLow = 1.90821492927058770002e-10 / 64.0;
  constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  const Vec2 shifted = x * kScale + kRound;
  const Vec2 k = shifted - kRound;
  const Vec2 r = (x - k * kStepHigh) - k * kStepLow;
  // k = 64 m + j sits in the low mantissa bits of `shifted`.
  const Mask2 bits = Mask2(shifted);
  const Vec2 table{kExp2Table[bits[0] & 63], kExp2Table[bits[1] & 63]};
  // A logical shift (SSE2 has no 64-bit arithmetic one); the bits it differs in are
  // shifted out.
  using Unsigned2 = std::uint64_t __attribute__((vector_size(16)));
  const Mask2 two_to_m = Mask2((Unsigned2(bits) >> 6) << 52) + Mask2(Broadcast(1.0));
  const Vec2 r2 = r * r;
  const Vec2 low = 1.0 + r;
  const Vec2 high = 0.5 + r * (1.0 / 6.0) + r2 * ((1.0 / 24.0) + r * (1.0 / 120.0));
  return (table * Vec2(two_to_m)) * (low + r2 * high);
}

}  // namespace handloop::tracker::internal

#endif  // HANDLOOP_TRACKER_INTERNAL_VEC2_H_

// splitmix64 (Steele, Lea and Flood 2014): the tracker's stateless hash of integers to
// random bits, so draws are pure functions of their keys (particles, forest training).
#ifndef HANDLOOP_TRACKER_INTERNAL_SPLITMIX_H_
#define HANDLOOP_TRACKER_INTERNAL_SPLITMIX_H_

#include <cstdint>

namespace handloop::tracker::internal {

inline std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace handloop::tracker::internal

#endif  // HANDLOOP_TRACKER_INTERNAL_SPLITMIX_H_

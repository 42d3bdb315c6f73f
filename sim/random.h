// Counter-based randomness (DESIGN.md): every draw is a pure function of
// (seed, stream, frame, index), computed with Random123's Philox4x32-10. Nothing here
// keeps state, so results cannot depend on thread count or call order, and no
// std::*_distribution (implementation-defined) is used: bits become numbers here.
#ifndef HANDLOOP_SIM_RANDOM_H_
#define HANDLOOP_SIM_RANDOM_H_

#include <array>
#include <cstdint>

namespace handloop::sim {

// Every consumer of randomness draws from its own stream, so adding draws to one
// effect never changes another's. Values are part of the output format: never
// renumber, only append.
enum class RandomStream : std::uint32_t {
  kSensorDepthNoise = 1,      // axial noise and amplitude noise, per pixel
  kSensorSubpixelJitter = 2,  // stratified sub-ray positions, per edge pixel
  kSensorEdgeJitter = 3,      // lateral edge jitter, per edge pixel
  kSensorFixedPattern = 4,    // fixed-pattern offset, per pixel (frame ignored)
  kSensorFrameEvents = 5,     // frame drops, timestamp jitter, invalid bursts, per frame
  kMotionRandomWalk = 6,      // scenario random walks: frame = knot, index = DOF, sub = walk
  kCameraPath = 7,            // egocentric camera yaw drift: frame = knot
  kDatasetItem = 8,           // dataset items: frame = item, index = block, sub = item >> 32
  kFaults = 9,                // injected faults: frame, index = pixel block, sub = fault
};

// 128 random bits of (seed, stream, frame, index, sub_index).
std::array<std::uint32_t, 4> RandomBits(std::uint64_t seed, RandomStream stream,
                                        std::uint32_t frame, std::uint32_t index,
                                        std::uint32_t sub_index = 0);

// RandomBits for the indices first_index .. first_index + count - 1 (sub_index 0),
// 4 words each into words[4 * i ..]: the same bits, faster for runs of pixels.
void RandomBitsRun(std::uint64_t seed, RandomStream stream, std::uint32_t frame,
                   std::uint32_t first_index, int count, std::uint32_t* words);

// Uniform in [0, 1) with 32 bits of resolution: (bits + 0.5) / 2^32 lies in (0, 1).
inline double UniformFromBits(std::uint32_t bits) {
  return (static_cast<double>(bits) + 0.5) * (1.0 / 4294967296.0);
}

// Standard normal by inversion of the CDF at UniformFromBits(bits): monotone in the
// bits, |value| < 6.3. Accurate to ~1e-9 (Acklam's rational approximation refined
// by one Halley step).
double StandardNormalFromBits(std::uint32_t bits);

// Standard normal from 16 bits, for per-pixel noise where speed matters: the exact
// inverse CDF at (bits + 0.5) / 65536 from a table, so |value| <= 4.33 and the
// distribution is the normal's at 16-bit resolution (variance 0.99998).
float StandardNormalFrom16Bits(std::uint16_t bits);
// The table behind StandardNormalFrom16Bits (65536 entries), for hot loops.
const float* StandardNormal16BitTable();

// The inverse of the standard normal CDF for p in (0, 1).
double InverseNormalCdf(double p);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_RANDOM_H_

#include "sim/internal/dataset_checksum.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>

namespace handloop::sim::internal {
namespace {

constexpr std::uint64_t kPrime = 0x100000001b3ULL;
// Runs shorter than this go byte by byte: the power costs up to 17 multiplications.
constexpr size_t kMinZeroRun = 32;

// kPrime^(2^k) modulo 2^64.
const std::array<std::uint64_t, 64>& PrimePowers() {
  static const std::array<std::uint64_t, 64> powers = [] {
    std::array<std::uint64_t, 64> p{};
    p[0] = kPrime;
    for (int k = 1; k < 64; ++k) p[k] = p[k - 1] * p[k - 1];
    return p;
  }();
  return powers;
}

std::uint64_t PrimePower(size_t n) {
  const std::array<std::uint64_t, 64>& powers = PrimePowers();
  std::uint64_t result = 1;
  for (int k = 0; n != 0; ++k, n >>= 1) {
    if (n & 1) result *= powers[k];
  }
  return result;
}

std::uint64_t Load64(const unsigned char* p) {
  std::uint64_t word;
  std::memcpy(&word, p, sizeof word);
  return word;
}

}  // namespace

std::uint64_t Fnv1a64Fast(const void* data, size_t size, std::uint64_t hash) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  size_t i = 0;
  while (i < size) {
    size_t run = i;
    while (run + 8 <= size && Load64(bytes + run) == 0) run += 8;
    if (run - i >= kMinZeroRun) {
      hash *= PrimePower(run - i);
      i = run;
    }
    // Byte by byte up to the end of the word after the zeros (or a short run).
    for (const size_t stop = std::min(size, run + 8); i < stop; ++i) {
      hash ^= bytes[i];
      hash *= kPrime;
    }
  }
  return hash;
}

std::string DatasetChecksum(const std::string& bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "fnv1a64:%016llx",
                static_cast<unsigned long long>(Fnv1a64Fast(bytes.data(), bytes.size())));
  return text;
}

}  // namespace handloop::sim::internal

// The dataset manifest's file checksums (sim/dataset_writer.h): FNV-1a 64, exactly
// sim/internal/fnv1a.h's, computed faster on the long runs of zero bytes a depth or
// label PNG is full of (no measurement, not hand). A zero byte leaves the hash's xor
// alone, so n of them multiply it by the FNV prime to the n: one power instead of n
// dependent multiplications.
#ifndef HANDLOOP_SIM_INTERNAL_DATASET_CHECKSUM_H_
#define HANDLOOP_SIM_INTERNAL_DATASET_CHECKSUM_H_

#include <cstddef>
#include <cstdint>
#include <string>

namespace handloop::sim::internal {

inline constexpr std::uint64_t kFnv1a64Offset = 0xcbf29ce484222325ULL;

// The FNV-1a 64 hash of size bytes continued from hash (kFnv1a64Offset to start one).
std::uint64_t Fnv1a64Fast(const void* data, size_t size, std::uint64_t hash = kFnv1a64Offset);

// "fnv1a64:" and 16 hex digits, as Fnv1a64::Hex.
std::string DatasetChecksum(const std::string& bytes);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_DATASET_CHECKSUM_H_

// FNV-1a 64: tiny, portable, and plenty for telling outputs apart (not security):
// the harness's output_hash and the dataset manifest's file checksums.
#ifndef HANDLOOP_SIM_INTERNAL_FNV1A_H_
#define HANDLOOP_SIM_INTERNAL_FNV1A_H_

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

namespace handloop::sim::internal {

class Fnv1a64 {
 public:
  void Bytes(const void* data, size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) {
      hash_ ^= bytes[i];
      hash_ *= 0x100000001b3ULL;
    }
  }
  // Little-endian, whatever the machine, so hashes compare across machines.
  void U64(std::uint64_t value) {
    unsigned char bytes[8];
    for (int i = 0; i < 8; ++i) bytes[i] = static_cast<unsigned char>(value >> (8 * i));
    Bytes(bytes, 8);
  }
  void Double(double value) {
    std::uint64_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    U64(bits);
  }
  void Text(const std::string& text) { Bytes(text.c_str(), text.size() + 1); }
  std::string Hex() const {
    char text[32];
    std::snprintf(text, sizeof text, "fnv1a64:%016llx", static_cast<unsigned long long>(hash_));
    return text;
  }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_FNV1A_H_

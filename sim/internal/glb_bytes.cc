#include "sim/internal/glb_bytes.h"

#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <vector>

namespace handloop::sim::internal {
namespace {

constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON", little endian
constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
constexpr size_t kHeaderBytes = 12;
constexpr size_t kChunkHeaderBytes = 8;

std::uint32_t ReadU32(const std::string& bytes, size_t offset) {
  std::uint32_t value = 0;
  std::memcpy(&value, bytes.data() + offset, sizeof(value));  // GLB is little endian
  return value;
}

}  // namespace

size_t ZeroUnreferencedGlbBytes(std::string* glb) {
  std::string& bytes = *glb;
  if (bytes.size() < kHeaderBytes + 2 * kChunkHeaderBytes || bytes.compare(0, 4, "glTF") != 0) {
    return 0;
  }
  const size_t json_length = ReadU32(bytes, kHeaderBytes);
  const size_t json_start = kHeaderBytes + kChunkHeaderBytes;
  if (ReadU32(bytes, kHeaderBytes + 4) != kChunkJson ||
      json_start + json_length + kChunkHeaderBytes > bytes.size()) {
    return 0;
  }
  const size_t bin_header = json_start + json_length;
  const size_t bin_length = ReadU32(bytes, bin_header);
  const size_t bin_start = bin_header + kChunkHeaderBytes;
  if (ReadU32(bytes, bin_header + 4) != kChunkBin || bin_start + bin_length > bytes.size())
    return 0;

  const nlohmann::json json =
      nlohmann::json::parse(bytes.begin() + json_start, bytes.begin() + bin_header, nullptr, false);
  if (json.is_discarded() || !json.contains("bufferViews")) return 0;
  std::vector<bool> referenced(bin_length, false);
  try {
    for (const auto& view : json.at("bufferViews")) {
      if (view.value("buffer", 0) != 0) continue;  // only buffer 0 lives in the BIN chunk
      const size_t offset = view.value("byteOffset", size_t{0});
      const size_t length = view.value("byteLength", size_t{0});
      for (size_t i = offset; i < offset + length && i < bin_length; ++i) referenced[i] = true;
    }
  } catch (const nlohmann::json::exception&) {
    return 0;  // views of the wrong JSON types: not a GLB this fix-up understands
  }
  size_t zeroed = 0;
  for (size_t i = 0; i < bin_length; ++i) {
    if (!referenced[i] && bytes[bin_start + i] != 0) {
      bytes[bin_start + i] = 0;
      ++zeroed;
    }
  }
  return zeroed;
}

}  // namespace handloop::sim::internal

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

std::optional<GlbLayout> FindGlbChunks(const std::string& bytes) {
  if (bytes.size() < kHeaderBytes + kChunkHeaderBytes || bytes.compare(0, 4, "glTF") != 0) {
    return std::nullopt;
  }
  GlbLayout layout;
  layout.json_length = ReadU32(bytes, kHeaderBytes);
  layout.json_start = kHeaderBytes + kChunkHeaderBytes;
  if (ReadU32(bytes, kHeaderBytes + 4) != kChunkJson ||
      layout.json_start + layout.json_length > bytes.size()) {
    return std::nullopt;
  }
  const size_t bin_header = layout.json_start + layout.json_length;
  if (bin_header + kChunkHeaderBytes <= bytes.size() &&
      ReadU32(bytes, bin_header + 4) == kChunkBin) {
    layout.has_bin = true;
    layout.bin_length = ReadU32(bytes, bin_header);
    layout.bin_start = bin_header + kChunkHeaderBytes;
    if (layout.bin_start + layout.bin_length > bytes.size()) return std::nullopt;
  }
  return layout;
}

size_t ZeroUnreferencedGlbBytes(std::string* glb) {
  std::string& bytes = *glb;
  const std::optional<GlbLayout> layout = FindGlbChunks(bytes);
  if (!layout || !layout->has_bin) return 0;
  const size_t bin_start = layout->bin_start, bin_length = layout->bin_length;
  const auto json_begin = bytes.begin() + static_cast<std::ptrdiff_t>(layout->json_start);
  const nlohmann::json json = nlohmann::json::parse(
      json_begin, json_begin + static_cast<std::ptrdiff_t>(layout->json_length), nullptr, false);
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

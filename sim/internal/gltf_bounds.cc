#include "sim/internal/gltf_bounds.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "sim/input_error.h"
#include "sim/internal/glb_bytes.h"
#include "sim/internal/json_lines.h"

namespace handloop::sim::internal {
namespace {

using nlohmann::json;
using Bytes = unsigned __int128;  // no sum or product of 64-bit sizes overflows

// The JSON chunk and the BIN chunk of a GLB.
struct GlbChunks {
  std::string json;
  std::optional<std::string> bin;
};

GlbChunks SplitGlb(const std::string& bytes, const std::string& where) {
  const std::optional<GlbLayout> layout = FindGlbChunks(bytes);
  if (!layout) {
    throw InputError(where + ": not a well-formed GLB (its header or chunk lengths do not " +
                     "match the file)");
  }
  GlbChunks chunks{bytes.substr(layout->json_start, layout->json_length), std::nullopt};
  if (layout->has_bin) chunks.bin = bytes.substr(layout->bin_start, layout->bin_length);
  return chunks;
}

// The array member `key` of the top-level object, empty if absent; InputError if it is
// something else (the checks below index into these arrays).
json ArrayMember(const json& gltf, const char* key) {
  const json& value = Member(gltf, key);
  if (value.is_null()) return json::array();
  if (!value.is_array()) throw InputError(std::string("glTF '") + key + "' is not an array");
  return value;
}

// A non-negative integer member, `fallback` if absent; InputError otherwise.
std::uint64_t Size(const json& object, const char* key, std::optional<std::uint64_t> fallback,
                   const std::string& what) {
  const json& value = Member(object, key);
  if (value.is_null() && fallback) return *fallback;
  if (!value.is_number_unsigned()) {
    throw InputError(what + ": '" + key + "' is not a non-negative integer");
  }
  return value.get<std::uint64_t>();
}

// The bytes of a base64 data: URI, nullopt if uri is not one; InputError if its
// base64 is not valid (assimp decodes leniently).
std::optional<std::string> DataUriBytes(const std::string& uri, const std::string& what) {
  const size_t marker = uri.find(";base64,");
  if (uri.rfind("data:", 0) != 0 || marker == std::string::npos) return std::nullopt;
  static const std::string kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::uint32_t bits = 0;
  int count = 0;
  size_t end = uri.size();
  while (end > marker + 8 && uri[end - 1] == '=') --end;
  for (size_t i = marker + 8; i < end; ++i) {
    const size_t value = kAlphabet.find(uri[i]);
    if (value == std::string::npos) throw InputError(what + ": data URI is not valid base64");
    bits = (bits << 6) | static_cast<std::uint32_t>(value);
    if (++count == 4) {
      out += static_cast<char>(bits >> 16);
      out += static_cast<char>(bits >> 8);
      out += static_cast<char>(bits);
      bits = 0;
      count = 0;
    }
  }
  if (count == 1) throw InputError(what + ": data URI is not valid base64");
  if (count >= 2) out += static_cast<char>(bits >> (6 * count - 8));
  if (count == 3) out += static_cast<char>(bits >> 2);
  return out;
}

// The data of buffer `index`: the BIN chunk, a data: URI or an external file.
std::string BufferData(const json& buffer, size_t index, const GlbChunks* glb,
                       const std::filesystem::path& file, const std::string& what) {
  const json& uri = Member(buffer, "uri");
  if (uri.is_null()) {
    if (glb != nullptr && index == 0 && glb->bin) return *glb->bin;
    throw InputError(what + " has no data (no uri and no GLB BIN chunk)");
  }
  if (!uri.is_string()) throw InputError(what + ": 'uri' is not text");
  const std::string text = uri.get<std::string>();
  if (auto bytes = DataUriBytes(text, what)) return std::move(*bytes);
  if (text.rfind("data:", 0) == 0) throw InputError(what + ": data URI is not base64");
  std::error_code error;
  if (!std::filesystem::is_regular_file(file.parent_path() / text, error)) {
    throw InputError(what + ": cannot read its file '" + text + "'");
  }
  return ReadWholeFile(file.parent_path() / text);
}

std::uint64_t ComponentBytes(const json& component_type, const std::string& what) {
  switch (component_type.is_number_unsigned() ? component_type.get<std::uint64_t>() : 0) {
    case 5120:
    case 5121:
      return 1;
    case 5122:
    case 5123:
      return 2;
    case 5125:
    case 5126:
      return 4;
    default:
      throw InputError(what + ": unknown componentType");
  }
}

std::uint64_t Components(const json& type, const std::string& what) {
  const std::string name = type.is_string() ? type.get<std::string>() : "";
  if (name == "SCALAR") return 1;
  if (name == "VEC2") return 2;
  if (name == "VEC3") return 3;
  if (name == "VEC4" || name == "MAT2") return 4;
  if (name == "MAT3") return 9;
  if (name == "MAT4") return 16;
  throw InputError(what + ": unknown type");
}

// count elements of `element` bytes, `stride` apart, from `offset` of view `view`.
void CheckInView(const std::vector<std::uint64_t>& view_lengths, const json& view_index,
                 std::uint64_t offset, std::uint64_t count, std::uint64_t element,
                 std::uint64_t stride, const std::string& what) {
  if (!view_index.is_number_unsigned() || view_index.get<std::uint64_t>() >= view_lengths.size()) {
    throw InputError(what + ": no such bufferView");
  }
  const std::uint64_t view = view_index.get<std::uint64_t>();
  if (count == 0) return;
  const Bytes end = Bytes(offset) + Bytes(stride) * (count - 1) + element;
  if (end > view_lengths[view]) {
    throw InputError(what + " reads past the end of bufferView " + std::to_string(view) + " (" +
                     std::to_string(view_lengths[view]) + " bytes)");
  }
}

void CheckAccessors(const json& accessors, const json& views,
                    const std::vector<std::uint64_t>& view_lengths) {
  for (size_t i = 0; i < accessors.size(); ++i) {
    const json& accessor = accessors[i];
    const std::string what = "glTF accessor " + std::to_string(i);
    const std::uint64_t count = Size(accessor, "count", std::nullopt, what);
    const std::uint64_t component = ComponentBytes(Member(accessor, "componentType"), what);
    const std::uint64_t element = component * Components(Member(accessor, "type"), what);
    const json& view = Member(accessor, "bufferView");
    if (!view.is_null()) {
      const json& view_object =
          view.is_number_unsigned() && view.get<std::uint64_t>() < views.size()
              ? views[view.get<std::uint64_t>()]
              : json();
      const std::uint64_t stride = Size(view_object, "byteStride", element, what);
      CheckInView(view_lengths, view, Size(accessor, "byteOffset", 0, what), count, element,
                  std::max(stride, element), what);
    }
    const json& sparse = Member(accessor, "sparse");
    if (sparse.is_null()) continue;
    const std::uint64_t sparse_count = Size(sparse, "count", std::nullopt, what + " sparse");
    const json& indices = Member(sparse, "indices");
    const json& values = Member(sparse, "values");
    const std::uint64_t index_bytes =
        ComponentBytes(Member(indices, "componentType"), what + " sparse indices");
    CheckInView(view_lengths, Member(indices, "bufferView"),
                Size(indices, "byteOffset", 0, what + " sparse indices"), sparse_count, index_bytes,
                index_bytes, what + " sparse indices");
    CheckInView(view_lengths, Member(values, "bufferView"),
                Size(values, "byteOffset", 0, what + " sparse values"), sparse_count, element,
                element, what + " sparse values");
  }
}

// Every index of every mesh primitive names one of its vertices (assimp 5.2 followed
// out-of-range indices of a line-loop primitive through a null pointer).
void CheckIndices(const json& meshes, const json& accessors, const json& views,
                  const std::vector<std::string>& buffers) {
  for (size_t m = 0; m < meshes.size(); ++m) {
    const json& primitives = Member(meshes[m], "primitives");
    for (size_t p = 0; primitives.is_array() && p < primitives.size(); ++p) {
      const std::string what = "glTF mesh " + std::to_string(m) + " primitive " + std::to_string(p);
      const json& indices = Member(primitives[p], "indices");
      if (indices.is_null()) continue;
      const json& position = Member(Member(primitives[p], "attributes"), "POSITION");
      if (!position.is_number_unsigned() || !indices.is_number_unsigned() ||
          position.get<std::uint64_t>() >= accessors.size() ||
          indices.get<std::uint64_t>() >= accessors.size()) {
        throw InputError(what + ": no POSITION or indices accessor");
      }
      const std::uint64_t vertices =
          Size(accessors[position.get<std::uint64_t>()], "count", std::nullopt, what);
      const json& accessor = accessors[indices.get<std::uint64_t>()];
      const json& component = Member(accessor, "componentType");
      if (Member(accessor, "type") != "SCALAR" || !Member(accessor, "sparse").is_null() ||
          (component != 5121 && component != 5123 && component != 5125)) {
        throw InputError(what + ": indices are not unsigned scalars");
      }
      const std::uint64_t size = ComponentBytes(component, what);
      const json& view_index = Member(accessor, "bufferView");
      if (view_index.is_null()) continue;                         // all zeros
      const json& view = views[view_index.get<std::uint64_t>()];  // checked in range
      const std::string& data = buffers[Size(view, "buffer", std::nullopt, what)];
      const std::uint64_t start =
          Size(view, "byteOffset", 0, what) + Size(accessor, "byteOffset", 0, what);
      const std::uint64_t stride = std::max(Size(view, "byteStride", size, what), size);
      const std::uint64_t count = Size(accessor, "count", std::nullopt, what);
      for (std::uint64_t i = 0; i < count; ++i) {
        std::uint32_t value = 0;  // little endian, as glTF
        for (std::uint64_t b = 0; b < size; ++b) {
          value |=
              static_cast<std::uint32_t>(static_cast<unsigned char>(data[start + i * stride + b]))
              << (8 * b);
        }
        if (value >= vertices) {
          throw InputError(what + ": index " + std::to_string(i) + " is " + std::to_string(value) +
                           ", beyond its " + std::to_string(vertices) + " vertices");
        }
      }
    }
  }
}

// assimp 5.2 dereferences a skin's inverse bind matrices unchecked (a skin without
// them crashed it; glTF makes them optional, a hand rig needs them anyway).
void CheckSkins(const json& skins, const json& accessors) {
  for (size_t i = 0; i < skins.size(); ++i) {
    const std::string what = "glTF skin " + std::to_string(i);
    const json& joints = Member(skins[i], "joints");
    const json& matrices = Member(skins[i], "inverseBindMatrices");
    if (!joints.is_array() || !matrices.is_number_unsigned() ||
        matrices.get<std::uint64_t>() >= accessors.size()) {
      throw InputError(what + " has no joints or no inverseBindMatrices accessor");
    }
    const json& accessor = accessors[matrices.get<std::uint64_t>()];
    if (Member(accessor, "type") != "MAT4" || Member(accessor, "componentType") != 5126 ||
        Size(accessor, "count", std::nullopt, what) < joints.size()) {
      throw InputError(what + ": inverseBindMatrices is not one float MAT4 per joint");
    }
  }
}

}  // namespace

void CheckGltfBounds(const std::filesystem::path& file, const std::string& where) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".glb" && extension != ".gltf") return;
  const std::string bytes = ReadWholeFile(file);
  std::optional<GlbChunks> glb;
  if (extension == ".glb") glb = SplitGlb(bytes, where);
  const json gltf = json::parse(glb ? glb->json : bytes, nullptr, false);
  // What this check cannot read, assimp must not read either (its lenient parser took
  // a name with a byte that is not UTF-8 and then crashed on the rest).
  if (gltf.is_discarded() || !gltf.is_object()) {
    throw InputError(where + ": its glTF JSON is not a valid UTF-8 JSON object");
  }

  try {
    const json buffers = ArrayMember(gltf, "buffers");
    const json views = ArrayMember(gltf, "bufferViews");
    const json accessors = ArrayMember(gltf, "accessors");
    std::vector<std::uint64_t> buffer_lengths;
    std::vector<std::string> buffer_data;
    for (size_t i = 0; i < buffers.size(); ++i) {
      const std::string what = "glTF buffer " + std::to_string(i);
      const std::uint64_t length = Size(buffers[i], "byteLength", std::nullopt, what);
      buffer_data.push_back(BufferData(buffers[i], i, glb ? &*glb : nullptr, file, what));
      if (length > buffer_data.back().size()) throw InputError(what + " is longer than its data");
      buffer_lengths.push_back(length);
    }
    std::vector<std::uint64_t> view_lengths;
    for (size_t i = 0; i < views.size(); ++i) {
      const std::string what = "glTF bufferView " + std::to_string(i);
      const std::uint64_t buffer = Size(views[i], "buffer", std::nullopt, what);
      const std::uint64_t length = Size(views[i], "byteLength", std::nullopt, what);
      if (buffer >= buffer_lengths.size() ||
          Bytes(Size(views[i], "byteOffset", 0, what)) + length > buffer_lengths[buffer]) {
        throw InputError(what + " lies outside its buffer");
      }
      view_lengths.push_back(length);
    }
    CheckAccessors(accessors, views, view_lengths);
    CheckSkins(ArrayMember(gltf, "skins"), accessors);
    CheckIndices(ArrayMember(gltf, "meshes"), accessors, views, buffer_data);
  } catch (const InputError& error) {
    throw InputError(where + ": " + error.what());
  }
}

}  // namespace handloop::sim::internal

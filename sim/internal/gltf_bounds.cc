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

// The JSON chunk and the BIN chunk's length of a GLB.
struct GlbChunks {
  std::string json;
  std::optional<std::uint64_t> bin_length;
};

GlbChunks SplitGlb(const std::string& bytes, const std::string& where) {
  const std::optional<GlbLayout> layout = FindGlbChunks(bytes);
  if (!layout) {
    throw InputError(where + ": not a well-formed GLB (its header or chunk lengths do not " +
                     "match the file)");
  }
  GlbChunks chunks{bytes.substr(layout->json_start, layout->json_length), std::nullopt};
  if (layout->has_bin) chunks.bin_length = layout->bin_length;
  return chunks;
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

// Bytes a base64 data: URI holds, nullopt if uri is not one.
std::optional<std::uint64_t> DataUriBytes(const std::string& uri) {
  const size_t marker = uri.find(";base64,");
  if (uri.rfind("data:", 0) != 0 || marker == std::string::npos) return std::nullopt;
  std::uint64_t characters = uri.size() - marker - 8;
  std::uint64_t padding = 0;
  for (size_t i = uri.size(); i > marker + 8 && uri[i - 1] == '=' && padding < 2; --i) ++padding;
  return characters / 4 * 3 - std::min(padding, characters / 4 * 3);
}

// Bytes available to buffer `index`: the BIN chunk, a data: URI or an external file.
std::uint64_t AvailableBytes(const json& buffer, size_t index, const GlbChunks* glb,
                             const std::filesystem::path& file, const std::string& what) {
  const json& uri = Member(buffer, "uri");
  if (uri.is_null()) {
    if (glb != nullptr && index == 0 && glb->bin_length) return *glb->bin_length;
    throw InputError(what + " has no data (no uri and no GLB BIN chunk)");
  }
  if (!uri.is_string()) throw InputError(what + ": 'uri' is not text");
  const std::string text = uri.get<std::string>();
  if (const auto bytes = DataUriBytes(text)) return *bytes;
  if (text.rfind("data:", 0) == 0) throw InputError(what + ": data URI is not base64");
  std::error_code error;
  const auto size = std::filesystem::file_size(file.parent_path() / text, error);
  if (error) throw InputError(what + ": cannot read its file '" + text + "'");
  return size;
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

// assimp 5.2 dereferences a skin's inverse bind matrices unchecked (a skin without
// them crashed it; glTF makes them optional, a hand rig needs them anyway).
void CheckSkins(const json& skins, const json& accessors) {
  for (size_t i = 0; skins.is_array() && i < skins.size(); ++i) {
    const std::string what = "glTF skin " + std::to_string(i);
    const json& joints = Member(skins[i], "joints");
    const json& matrices = Member(skins[i], "inverseBindMatrices");
    if (!joints.is_array() || !matrices.is_number_unsigned() || !accessors.is_array() ||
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
    const json& buffers = Member(gltf, "buffers");
    const json& views = Member(gltf, "bufferViews");
    const json& accessors = Member(gltf, "accessors");
    std::vector<std::uint64_t> buffer_lengths;
    for (size_t i = 0; buffers.is_array() && i < buffers.size(); ++i) {
      const std::string what = "glTF buffer " + std::to_string(i);
      const std::uint64_t length = Size(buffers[i], "byteLength", std::nullopt, what);
      if (length > AvailableBytes(buffers[i], i, glb ? &*glb : nullptr, file, what)) {
        throw InputError(what + " is longer than its data");
      }
      buffer_lengths.push_back(length);
    }
    std::vector<std::uint64_t> view_lengths;
    for (size_t i = 0; views.is_array() && i < views.size(); ++i) {
      const std::string what = "glTF bufferView " + std::to_string(i);
      const std::uint64_t buffer = Size(views[i], "buffer", std::nullopt, what);
      const std::uint64_t length = Size(views[i], "byteLength", std::nullopt, what);
      if (buffer >= buffer_lengths.size() ||
          Bytes(Size(views[i], "byteOffset", 0, what)) + length > buffer_lengths[buffer]) {
        throw InputError(what + " lies outside its buffer");
      }
      view_lengths.push_back(length);
    }
    if (accessors.is_array()) CheckAccessors(accessors, views, view_lengths);
    CheckSkins(Member(gltf, "skins"), accessors);
  } catch (const InputError& error) {
    throw InputError(where + ": " + error.what());
  }
}

}  // namespace handloop::sim::internal

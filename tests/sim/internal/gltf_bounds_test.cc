#include "sim/internal/gltf_bounds.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/rig_io.h"
#include "tests/sim/test_hands.h"
#include "tests/sim/test_helpers.h"

namespace handloop::sim::internal {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using testing::InputErrorMessage;

// A GLB of `gltf` and `bin`.
std::string Glb(const json& gltf, const std::string& bin) {
  return testing::GlbBytes(gltf.dump(), bin);
}

// 4 floats of vertex data in view 0, 2 shorts of indices in view 1.
json Model() {
  return json::parse(R"({
    "buffers": [{"byteLength": 20}],
    "bufferViews": [{"buffer": 0, "byteLength": 16}, {"buffer": 0, "byteOffset": 16, "byteLength": 4}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 1, "type": "VEC4"},
                  {"bufferView": 1, "componentType": 5123, "count": 2, "type": "SCALAR"}]})");
}

std::string Write(const std::string& name, const std::string& bytes) {
  // A folder per test and file: ctest runs the tests of this file in parallel.
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string path = testing::FreshTempDir("gltf_bounds_" + test + "_" + name) + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string Refusal(const std::string& name, const std::string& bytes) {
  const std::string path = Write(name, bytes);
  return InputErrorMessage([&] { CheckGltfBounds(path, "mesh 'm'"); });
}

TEST(GltfBounds, AcceptsAConsistentFileAndTheCommittedMeshes) {
  EXPECT_EQ(Refusal("ok.glb", Glb(Model(), std::string(20, 'x'))), "(no InputError)");
  for (const char* mesh : {"hand_right.glb", "hand_left.glb"}) {
    const std::string path = std::string(HANDLOOP_SOURCE_DIR) + "/meshes/" + mesh;
    EXPECT_EQ(InputErrorMessage([&] { CheckGltfBounds(path, mesh); }), "(no InputError)");
  }
  EXPECT_EQ(Refusal("any.fbx", "not looked at"), "(no InputError)");
}

TEST(GltfBounds, RefusesDataOutsideWhatHoldsIt) {
  json gltf = Model();
  gltf["accessors"][1]["byteOffset"] = 1;  // 2 shorts from byte 1 of a 4-byte view
  EXPECT_THAT(Refusal("a.glb", Glb(gltf, std::string(20, 'x'))),
              HasSubstr("mesh 'm': glTF accessor 1 reads past the end of bufferView 1"));
  gltf = Model();
  gltf["bufferViews"][0]["byteStride"] = 32;
  gltf["accessors"][0]["count"] = 2;
  EXPECT_THAT(Refusal("b.glb", Glb(gltf, std::string(20, 'x'))),
              HasSubstr("accessor 0 reads past the end of bufferView 0"));
  gltf = Model();
  gltf["bufferViews"][1]["byteOffset"] = 17;
  EXPECT_THAT(Refusal("c.glb", Glb(gltf, std::string(20, 'x'))),
              HasSubstr("glTF bufferView 1 lies outside its buffer"));
  gltf = Model();
  gltf["buffers"][0]["byteLength"] = 24;
  EXPECT_THAT(Refusal("d.glb", Glb(gltf, std::string(20, 'x'))),
              HasSubstr("glTF buffer 0 is longer than its data"));
  gltf = Model();
  gltf["accessors"][0]["count"] = -1;
  EXPECT_THAT(Refusal("e.glb", Glb(gltf, std::string(20, 'x'))),
              HasSubstr("accessor 0: 'count' is not a non-negative integer"));
  gltf = Model();
  gltf["accessors"][0]["bufferView"] = 7;
  EXPECT_THAT(Refusal("f.glb", Glb(gltf, std::string(20, 'x'))), HasSubstr("no such bufferView"));
  std::string not_utf8 = Model().dump();
  not_utf8.insert(not_utf8.find("buffers") + 3, "\x8d");  // the third finding's byte
  EXPECT_THAT(Refusal("h.gltf", not_utf8), HasSubstr("is not a valid UTF-8 JSON object"));
  std::string truncated = Glb(Model(), std::string(20, 'x'));
  truncated.resize(truncated.size() - 8);
  EXPECT_THAT(Refusal("g.glb", truncated), HasSubstr("not a well-formed GLB"));
}

TEST(GltfBounds, ChecksDataUrisAndExternalBuffersOfTextGltf) {
  json gltf = Model();
  gltf["buffers"][0]["uri"] = "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAAAAAA==";
  EXPECT_THAT(Refusal("a.gltf", gltf.dump()), HasSubstr("glTF buffer 0 is longer than its data"));
  gltf["buffers"][0]["uri"] = "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAAAAAAAAAAAA";
  EXPECT_EQ(Refusal("b.gltf", gltf.dump()), "(no InputError)");  // 21 bytes hold 20
  gltf["buffers"][0]["uri"] = "data:application/octet-stream;base64,AAAA AAAAAAAAAAAAAAAAAAAAAAAA";
  EXPECT_THAT(Refusal("s.gltf", gltf.dump()), HasSubstr("data URI is not valid base64"));
  gltf["buffers"][0]["uri"] = "missing.bin";
  EXPECT_THAT(Refusal("c.gltf", gltf.dump()), HasSubstr("cannot read its file 'missing.bin'"));
}

// Top-level members the check indexes must be arrays: an object for bufferViews let a
// JSON type error escape without the file's name.
TEST(GltfBounds, RefusesTopLevelMembersThatAreNotArrays) {
  json gltf = Model();
  gltf["buffers"][0]["uri"] = "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAAAAAAAAAAAA";
  for (const char* key : {"buffers", "bufferViews", "accessors", "meshes", "skins"}) {
    json bad = gltf;
    bad[key] = json{{"a", 1}};
    EXPECT_EQ(Refusal(std::string(key) + ".gltf", bad.dump()),
              std::string("mesh 'm': glTF '") + key + "' is not an array");
  }
}

// The mesh_fuzzer findings: an accessor's byteOffset 0 -> 5 in the cut-down hand made
// assimp 5.2 copy past its buffer. The loader now refuses the file first.
TEST(GltfBounds, TheRigLoaderRefusesTheFuzzFinding) {
  const std::string path = std::string(HANDLOOP_SOURCE_DIR) + "/meshes/hand_right.glb";
  std::ifstream in(path, std::ios::binary);
  const std::string glb((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::uint32_t json_length = 0;
  std::memcpy(&json_length, glb.data() + 12, 4);
  json gltf = json::parse(glb.substr(20, json_length));
  const std::string bin = glb.substr(20 + json_length + 8);
  json damaged = gltf;
  const size_t last = gltf["accessors"].size() - 1;
  damaged["accessors"][last]["byteOffset"] = 5;
  const std::string offset = Write("offset.glb", Glb(damaged, bin));
  EXPECT_THAT(InputErrorMessage([&] { LoadHandRig(offset); }),
              HasSubstr("glTF accessor " + std::to_string(last) + " reads past the end"));
  // The fourth: a line-loop primitive whose indices name vertices it does not have.
  damaged = gltf;
  damaged["meshes"][0]["primitives"][0]["mode"] = 2;
  std::string bad_index_bin = bin;
  const json& indices = gltf["accessors"][gltf["meshes"][0]["primitives"][0]["indices"].get<int>()];
  const size_t at = gltf["bufferViews"][indices["bufferView"].get<int>()].value("byteOffset", 0) +
                    indices.value("byteOffset", 0);
  bad_index_bin[at] = bad_index_bin[at + 1] = '\x2c';  // 11308, as in the finding
  const std::string bad_index = Write("bad_index.glb", Glb(damaged, bad_index_bin));
  EXPECT_THAT(InputErrorMessage([&] { LoadHandRig(bad_index); }),
              HasSubstr("glTF mesh 0 primitive 0: index 0 is 11308, beyond its"));
  // The second: a skin whose "inverseBindMatrices" key a mutation renamed (a null read).
  damaged = gltf;
  damaged["skins"][0].erase("inverseBindMatrices");
  const std::string no_matrices = Write("no_matrices.glb", Glb(damaged, bin));
  EXPECT_THAT(InputErrorMessage([&] { LoadHandRig(no_matrices); }),
              HasSubstr("glTF skin 0 has no joints or no inverseBindMatrices accessor"));
  damaged = gltf;
  damaged["skins"][0]["joints"].push_back(0);  // one joint more than matrices
  const std::string short_matrices = Write("short_matrices.glb", Glb(damaged, bin));
  EXPECT_THAT(InputErrorMessage([&] { LoadHandRig(short_matrices); }),
              HasSubstr("inverseBindMatrices is not one float MAT4 per joint"));
}

// The fourth finding's file itself (the minimized crash, without the fuzzer's format byte).
TEST(GltfBounds, TheRigLoaderRefusesTheLineLoopFinding) {
  const std::string path = std::string(HANDLOOP_SOURCE_DIR) +
                           "/tests/data/fuzz_regressions/mesh_line_loop_out_of_range_indices.glb";
  EXPECT_THAT(InputErrorMessage([&] { LoadHandRig(path); }),
              HasSubstr("glTF mesh 0 primitive 0: index 0 is 11312, beyond its 48 vertices"));
}

}  // namespace
}  // namespace handloop::sim::internal

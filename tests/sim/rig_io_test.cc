#include "sim/rig_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "sim/input_error.h"
#include "sim/skinning.h"
#include "tests/sim/test_hands.h"

namespace handloop::sim {
namespace {

using ::testing::HasSubstr;

std::string LoadError(const std::string& path, const RigLoadOptions& options = {}) {
  try {
    LoadHandRig(path, options);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

// WebXR hand-joint names, in our joint order.
std::array<std::string, kNumJoints> WebXrNames(const std::string& prefix) {
  std::array<std::string, kNumJoints> names;
  names[kForearm] = prefix + "forearm";
  names[kWrist] = prefix + "wrist";
  const char* thumb[4] = {"thumb-metacarpal", "thumb-phalanx-proximal", "thumb-phalanx-distal",
                          "thumb-tip"};
  for (int k = 0; k < 4; ++k) names[kThumbCmc + k] = prefix + thumb[k];
  const char* fingers[4] = {"index-finger", "middle-finger", "ring-finger", "pinky-finger"};
  const char* parts[4] = {"-phalanx-proximal", "-phalanx-intermediate", "-phalanx-distal", "-tip"};
  for (int finger = kIndex; finger <= kPinky; ++finger) {
    for (int k = 0; k < 4; ++k) {
      names[FingerFirstJoint(finger) + k] = prefix + fingers[finger - 1] + parts[k];
    }
  }
  return names;
}

void ExpectSameRig(const HandRig& expected, const HandRig& actual, double tolerance_mm) {
  ASSERT_EQ(expected.mesh.vertices.size(), actual.mesh.vertices.size());
  ASSERT_EQ(expected.mesh.triangles.size(), actual.mesh.triangles.size());
  EXPECT_EQ(expected.side, actual.side);
  for (int joint = 0; joint < kNumJoints; ++joint) {
    EXPECT_LT((expected.mesh.joints[joint] - actual.mesh.joints[joint]).norm(), tolerance_mm)
        << JointName(joint);
  }
  for (size_t v = 0; v < expected.mesh.vertices.size(); ++v) {
    ASSERT_LT((expected.mesh.vertices[v] - actual.mesh.vertices[v]).norm(), tolerance_mm) << v;
    EXPECT_EQ(expected.labels[v], actual.labels[v]) << v;
  }
}

TEST(RigIo, OurGlbRoundTrips) {
  const std::string dir = testing::FreshTempDir("rig_round_trip");
  const HandMesh mesh = testing::MakeBoxHand();
  SaveHandMesh(mesh, Side::kRight, dir + "/hand.glb");
  RigLoadReport report;
  const HandRig loaded = LoadHandRig(dir + "/hand.glb", {}, &report);
  EXPECT_TRUE(report.units_detected);
  EXPECT_DOUBLE_EQ(report.millimetres_per_unit, 1000.0);
  ExpectSameRig(BuildRig(mesh, Side::kRight), loaded, 1e-3);
  EXPECT_FALSE(std::filesystem::exists(dir + "/hand.glb.partial"));
}

TEST(RigIo, SavingIsAPureFunctionOfTheMesh) {
  const std::string dir = testing::FreshTempDir("rig_pure");
  const HandMesh mesh = testing::MakeBoxHand();
  SaveHandMesh(mesh, Side::kRight, dir + "/a.glb");
  // Dirty the heap between the two writes: the exporter's gaps must not show it.
  std::vector<std::string> junk(200, std::string(4096, '\x5a'));
  junk.clear();
  SaveHandMesh(mesh, Side::kRight, dir + "/b.glb");
  std::ifstream a(dir + "/a.glb", std::ios::binary), b(dir + "/b.glb", std::ios::binary);
  const std::string bytes_a((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
  const std::string bytes_b((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  EXPECT_GT(bytes_a.size(), 1000u);
  EXPECT_TRUE(bytes_a == bytes_b);
}

TEST(RigIo, SideIsKeptInTheFile) {
  const std::string dir = testing::FreshTempDir("rig_side");
  HandMesh mesh = testing::MakeBoxHand();
  for (auto& v : mesh.vertices) v.x() = -v.x();
  for (auto& j : mesh.joints) j.x() = -j.x();
  SaveHandMesh(mesh, Side::kLeft, dir + "/left.glb");
  EXPECT_EQ(LoadHandRig(dir + "/left.glb").side, Side::kLeft);
}

TEST(RigIo, FlatWebXrRigWithoutTipsLoadsAndPoses) {
  const std::string dir = testing::FreshTempDir("rig_webxr");
  const HandMesh mesh = testing::MakeBoxHand();
  // FBX as ASCII: assimp 5.2 cannot read back its own binary FBX ("block offset is
  // out of range"); real binary FBX assets from other tools load through the same path.
  for (const std::string format : {"glb2", "collada", "fbxa"}) {
    RigSaveOptions options;
    options.format = format;
    options.flat_hierarchy = true;
    options.tip_bones = false;
    options.bone_names = WebXrNames("");
    const std::string extension = format == "glb2" ? ".glb" : format == "collada" ? ".dae" : ".fbx";
    const std::string path = dir + "/webxr" + extension;
    SaveHandMesh(mesh, Side::kRight, path, options);
    RigLoadReport report;
    const HandRig rig = LoadHandRig(path, {}, &report);
    const HandRig reference = BuildRig(mesh, Side::kRight);
    // Tips come from the farthest vertex of each distal box: its far corner.
    for (int finger = 0; finger < kNumFingers; ++finger) {
      const int tip = FingerFirstJoint(finger) + 3;
      EXPECT_LT((rig.mesh.joints[tip] - reference.mesh.joints[tip]).norm(), 12.0) << format;
    }
    EXPECT_EQ(std::count_if(report.warnings.begin(), report.warnings.end(),
                            [](const std::string& w) {
                              return w.find("farthest vertex") != std::string::npos;
                            }),
              5)
        << format;
    for (int joint = kWrist; joint < kNumJoints; ++joint) {
      if (IsTipJoint(joint)) continue;
      EXPECT_LT((rig.mesh.joints[joint] - reference.mesh.joints[joint]).norm(), 1e-3)
          << format << " " << JointName(joint);
    }
    // The same pose drives it like our own rig.
    const HandPose fist = *FindNamedPose("fist");
    const PosedSkeleton posed = PoseSkeleton(rig, fist);
    const PosedSkeleton expected = PoseSkeleton(reference, fist);
    EXPECT_LT((posed.joint_positions[kIndexDip] - expected.joint_positions[kIndexDip]).norm(), 1e-3)
        << format;
  }
}

TEST(RigIo, MetresAndMillimetresGiveTheSameHand) {
  const std::string dir = testing::FreshTempDir("rig_units");
  const HandMesh mesh = testing::MakeBoxHand();
  RigSaveOptions millimetres;
  millimetres.millimetres_per_unit = 1.0;
  SaveHandMesh(mesh, Side::kRight, dir + "/mm.glb", millimetres);
  SaveHandMesh(mesh, Side::kRight, dir + "/m.glb");
  RigLoadReport mm_report;
  const HandRig from_mm = LoadHandRig(dir + "/mm.glb", {}, &mm_report);
  EXPECT_DOUBLE_EQ(mm_report.millimetres_per_unit, 1.0);
  ExpectSameRig(LoadHandRig(dir + "/m.glb"), from_mm, 1e-3);
  // An explicit unit overrides detection.
  RigLoadOptions wrong;
  wrong.millimetres_per_unit = 1000.0;
  EXPECT_GT(HandLength(LoadHandRig(dir + "/mm.glb", wrong).mesh), 1e4);
}

TEST(RigIo, JointMapFileNamesUnknownBones) {
  const std::string dir = testing::FreshTempDir("rig_map");
  const HandMesh mesh = testing::MakeBoxHand();
  RigSaveOptions options;
  for (int joint = 0; joint < kNumJoints; ++joint)
    options.bone_names[joint] = "Bone" + std::to_string(joint);
  SaveHandMesh(mesh, Side::kRight, dir + "/custom.glb", options);
  EXPECT_THAT(LoadError(dir + "/custom.glb"), HasSubstr("bone 'Bone0' maps to no hand joint"));
  // An unknown bone that moves no vertex is ignored: here the tips, which carry no skin.
  RigSaveOptions extra_tips;
  for (int finger = 0; finger < kNumFingers; ++finger) {
    extra_tips.bone_names[FingerFirstJoint(finger) + 3] = "Helper" + std::to_string(finger);
  }
  SaveHandMesh(mesh, Side::kRight, dir + "/helpers.glb", extra_tips);
  RigLoadReport report;
  LoadHandRig(dir + "/helpers.glb", {}, &report);
  EXPECT_THAT(report.warnings, ::testing::Contains(HasSubstr("bone 'Helper0' moves no vertex")));
  {
    std::ofstream map(dir + "/map.yaml");
    map << "side: right\njoints:\n";
    for (int joint = 0; joint < kNumJoints; ++joint)
      map << "  Bone" << joint << ": " << JointName(joint) << "\n";
  }
  RigLoadOptions with_map;
  with_map.joint_map_file = dir + "/map.yaml";
  ExpectSameRig(BuildRig(mesh, Side::kRight), LoadHandRig(dir + "/custom.glb", with_map), 1e-3);
  {
    std::ofstream map(dir + "/bad_map.yaml");
    map << "joints:\n  Bone0: elbow\n";
  }
  with_map.joint_map_file = dir + "/bad_map.yaml";
  EXPECT_THAT(LoadError(dir + "/custom.glb", with_map),
              HasSubstr("bad_map.yaml': line 2: bone 'Bone0' maps to unknown joint 'elbow'"));
}

TEST(RigIo, BadFilesAreRefusedWithTheirName) {
  const std::string dir = testing::FreshTempDir("rig_bad");
  EXPECT_THAT(LoadError(dir + "/missing.glb"), HasSubstr("missing.glb': file not found"));

  const HandMesh mesh = testing::MakeBoxHand();
  SaveHandMesh(mesh, Side::kRight, dir + "/hand.glb");
  std::ifstream in(dir + "/hand.glb", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir + "/truncated.glb", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_THAT(LoadError(dir + "/truncated.glb"),
              HasSubstr("truncated.glb': not a well-formed GLB"));
  std::string corrupt = bytes;
  for (size_t i = 20; i < 200 && i < corrupt.size(); ++i) corrupt[i] = '#';
  std::ofstream(dir + "/corrupt.glb", std::ios::binary) << corrupt;
  EXPECT_THAT(LoadError(dir + "/corrupt.glb"),
              HasSubstr("corrupt.glb': its glTF JSON is not a valid UTF-8 JSON object"));

  HandMesh unskinned = mesh;
  RigSaveOptions duplicated;
  duplicated.bone_names[kIndexPip] = "index-finger-phalanx-proximal";
  SaveHandMesh(mesh, Side::kRight, dir + "/duplicated.glb", duplicated);
  EXPECT_THAT(
      LoadError(dir + "/duplicated.glb"),
      HasSubstr("'index_mcp' and 'index-finger-phalanx-proximal' both map to joint 'index_mcp'"));

  for (auto& influences : unskinned.skin) influences.weights = {0, 0, 0, 0};
  SaveHandMesh(unskinned, Side::kRight, dir + "/unweighted.glb");
  EXPECT_THAT(LoadError(dir + "/unweighted.glb"), HasSubstr("vertices have no skin weights"));

  std::ofstream(dir + "/rigid.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_THAT(LoadError(dir + "/rigid.obj"), HasSubstr("rigid.obj': no skinned mesh (no bones)"));
}

}  // namespace
}  // namespace handloop::sim

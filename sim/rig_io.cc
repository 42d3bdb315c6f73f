#include "sim/rig_io.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "sim/input_error.h"
#include "sim/internal/glb_bytes.h"
#include "sim/internal/gltf_bounds.h"
#include "sim/internal/joint_names.h"

namespace handloop::sim {
namespace {

using internal::BuiltInJointForBone;
using internal::kRigidToWrist;
using internal::SideFromName;

struct JointMapFile {
  std::map<std::string, int> joints;  // raw bone name -> joint or kRigidToWrist
  std::optional<Side> side;
  std::optional<double> millimetres_per_unit;
};

std::optional<double> MillimetresPerUnitName(const std::string& units) {
  if (units == "m") return 1000.0;
  if (units == "cm") return 10.0;
  if (units == "mm") return 1.0;
  return std::nullopt;
}

JointMapFile ParseJointMap(const YAML::Node& root, const std::string& where);

JointMapFile ReadJointMapFile(const std::string& path) {
  const std::string where = "joint map '" + path + "'";
  if (!std::filesystem::is_regular_file(path)) throw InputError(where + ": file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& error) {
    throw InputError(where + ": line " + std::to_string(error.mark.line + 1) + ": " + error.msg);
  }
  if (!root.IsMap()) throw InputError(where + ": expected a mapping with a 'joints' key");
  try {
    return ParseJointMap(root, where);
  } catch (const YAML::Exception& error) {
    // A key or value of the wrong kind (a list where a name belongs, ...).
    throw InputError(where + ": line " + std::to_string(error.mark.line + 1) + ": " + error.msg);
  }
}

JointMapFile ParseJointMap(const YAML::Node& root, const std::string& where) {
  JointMapFile map;
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    const std::string at = where + ": line " + std::to_string(entry.first.Mark().line + 1) + ": ";
    if (key == "side") {
      const std::string side = entry.second.as<std::string>("");
      if (side != "left" && side != "right") throw InputError(at + "side must be left or right");
      map.side = side == "left" ? Side::kLeft : Side::kRight;
    } else if (key == "units") {
      map.millimetres_per_unit = MillimetresPerUnitName(entry.second.as<std::string>(""));
      if (!map.millimetres_per_unit) throw InputError(at + "units must be m, cm or mm");
    } else if (key == "joints") {
      if (!entry.second.IsMap()) throw InputError(at + "'joints' must map bone names to joints");
      for (const auto& joint : entry.second) {
        const std::string bone = joint.first.as<std::string>();
        const std::string ours = joint.second.as<std::string>("");
        const std::string joint_at =
            where + ": line " + std::to_string(joint.first.Mark().line + 1) + ": ";
        if (ours == "palm") {
          map.joints[bone] = kRigidToWrist;
        } else if (const auto id = FindJoint(ours)) {
          map.joints[bone] = *id;
        } else {
          throw InputError(joint_at + "bone '" + bone + "' maps to unknown joint '" + ours + "'");
        }
      }
    } else {
      throw InputError(at + "unknown key '" + key + "' (valid: side, units, joints)");
    }
  }
  return map;
}

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d result;
  result << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
      m.d3, m.d4;
  return result;
}

// Accumulates the skin of all skinned meshes of a scene in our joints.
struct GatheredSkin {
  HandMesh mesh;
  std::vector<std::map<int, float>> weights;  // per vertex: joint -> summed weight
  std::array<bool, kNumJoints> has_joint{};
  std::optional<Side> side_hint;
};

void CollectSideHints(const aiNode* node, std::optional<Side>* side) {
  if (!*side) *side = SideFromName(node->mName.C_Str());
  for (unsigned i = 0; i < node->mNumChildren; ++i) CollectSideHints(node->mChildren[i], side);
}

GatheredSkin GatherSkin(const aiScene& scene, const JointMapFile& map, const std::string& where,
                        RigLoadReport* report) {
  GatheredSkin gathered;
  std::map<int, std::string> joint_sources;  // joint -> bone name that gave it
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    if (mesh.mNumBones == 0) {
      report->warnings.push_back(where + ": mesh '" + mesh.mName.C_Str() +
                                 "' has no skin; skipped");
      continue;
    }
    const int base = static_cast<int>(gathered.mesh.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      gathered.mesh.vertices.emplace_back(p.x, p.y, p.z);
    }
    gathered.weights.resize(gathered.mesh.vertices.size());
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      gathered.mesh.triangles.emplace_back(base + face.mIndices[0], base + face.mIndices[1],
                                           base + face.mIndices[2]);
    }
    for (unsigned b = 0; b < mesh.mNumBones; ++b) {
      const aiBone& bone = *mesh.mBones[b];
      const std::string name = bone.mName.C_Str();
      std::optional<int> joint;
      if (const auto it = map.joints.find(name); it != map.joints.end()) joint = it->second;
      if (!joint) joint = BuiltInJointForBone(name);
      if (!joint) {
        // Helper bones that move no vertex (an armature root, an IK target) are
        // harmless; a bone that carries skin must be named.
        bool weighted = false;
        for (unsigned w = 0; w < bone.mNumWeights && !weighted; ++w) {
          weighted = bone.mWeights[w].mWeight > 0.f;
        }
        if (weighted) {
          throw InputError(where + ": bone '" + name +
                           "' maps to no hand joint (pass a joint map file to name it)");
        }
        report->warnings.push_back(where + ": bone '" + name + "' moves no vertex; ignored");
        continue;
      }
      if (!gathered.side_hint) gathered.side_hint = SideFromName(name);
      const int target = *joint == kRigidToWrist ? kWrist : *joint;
      if (*joint != kRigidToWrist) {
        const auto [it, inserted] = joint_sources.emplace(*joint, name);
        if (!inserted && it->second != name) {
          throw InputError(where + ": bones '" + it->second + "' and '" + name +
                           "' both map to joint '" + std::string(JointName(*joint)) + "'");
        }
        // The joint sits at the bone's origin in the bind pose.
        const Eigen::Matrix4d bind = ToEigen(bone.mOffsetMatrix).inverse();
        const Eigen::Vector3d position = bind.block<3, 1>(0, 3);
        if (!position.allFinite()) {
          throw InputError(where + ": bone '" + name +
                           "' has a singular or non-finite bind matrix");
        }
        // Meshes are merged in their own spaces, which is only right if they agree on
        // where every joint is.
        if (gathered.has_joint[*joint] &&
            (position - gathered.mesh.joints[*joint]).norm() > 1e-6 * (1.0 + position.norm())) {
          throw InputError(where + ": meshes disagree on where bone '" + name +
                           "' is bound (several meshes in different frames are not supported)");
        }
        gathered.mesh.joints[*joint] = position;
        gathered.has_joint[*joint] = true;
      }
      for (unsigned w = 0; w < bone.mNumWeights; ++w) {
        const aiVertexWeight& weight = bone.mWeights[w];
        if (weight.mVertexId >= mesh.mNumVertices || !std::isfinite(weight.mWeight) ||
            weight.mWeight < 0.f) {
          throw InputError(where + ": bone '" + name + "' has an invalid vertex weight");
        }
        if (weight.mWeight > 0.f)
          gathered.weights[base + weight.mVertexId][target] += weight.mWeight;
      }
    }
  }
  if (gathered.mesh.vertices.empty()) throw InputError(where + ": no skinned mesh (no bones)");
  return gathered;
}

// Keeps the four largest influences of each vertex, renormalised.
void FinishWeights(GatheredSkin* gathered, const std::string& where) {
  int unweighted = 0;
  gathered->mesh.skin.resize(gathered->mesh.vertices.size());
  for (size_t v = 0; v < gathered->weights.size(); ++v) {
    std::vector<std::pair<float, int>> sorted;
    for (const auto& [joint, weight] : gathered->weights[v]) sorted.emplace_back(weight, joint);
    // Largest weight first; ties by joint index so the order is deterministic.
    std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    });
    if (sorted.size() > 4) sorted.resize(4);
    float total = 0.f;
    for (const auto& entry : sorted) total += entry.first;
    if (total <= 0.f) {
      ++unweighted;
      continue;
    }
    SkinInfluences& influences = gathered->mesh.skin[v];
    for (size_t slot = 0; slot < sorted.size(); ++slot) {
      influences.joints[slot] = sorted[slot].second;
      influences.weights[slot] = sorted[slot].first / total;
    }
  }
  if (unweighted > 0) {
    throw InputError(where + ": " + std::to_string(unweighted) + " vertices have no skin weights");
  }
}

// Tips missing from the rig: the skinned vertex of the distal bone farthest from its
// joint. A missing forearm root: half a palm length behind the wrist.
void CompleteJoints(GatheredSkin* gathered, const std::string& where, RigLoadReport* report) {
  HandMesh& mesh = gathered->mesh;
  std::string missing;
  for (int joint = kWrist; joint < kNumJoints; ++joint) {
    if (!gathered->has_joint[joint] && !IsTipJoint(joint)) {
      missing += (missing.empty() ? "" : ", ") + std::string(JointName(joint));
    }
  }
  if (!missing.empty()) throw InputError(where + ": missing joints: " + missing);
  for (int finger = 0; finger < kNumFingers; ++finger) {
    const int tip = FingerFirstJoint(finger) + 3;
    if (gathered->has_joint[tip]) continue;
    const int distal = tip - 1;
    double farthest = -1.0;
    for (size_t v = 0; v < mesh.vertices.size(); ++v) {
      if (mesh.skin[v].joints[0] != distal) continue;
      const double distance = (mesh.vertices[v].cast<double>() - mesh.joints[distal]).norm();
      if (distance > farthest) {
        farthest = distance;
        mesh.joints[tip] = mesh.vertices[v].cast<double>();
      }
    }
    if (farthest < 0.0) {
      throw InputError(where + ": no tip joint and no vertex on bone '" +
                       std::string(JointName(distal)) + "' to place '" +
                       std::string(JointName(tip)) + "'");
    }
    report->warnings.push_back(where + ": '" + std::string(JointName(tip)) +
                               "' taken from the farthest vertex of its distal bone");
  }
  if (!gathered->has_joint[kForearm]) {
    mesh.joints[kForearm] =
        mesh.joints[kWrist] + 0.5 * (mesh.joints[kWrist] - mesh.joints[kMiddleMcp]);
  }
}

}  // namespace

HandRig LoadHandRig(const std::string& path, const RigLoadOptions& options, RigLoadReport* report) {
  RigLoadReport local_report;
  if (report == nullptr) report = &local_report;
  const std::string where = "mesh '" + path + "'";
  if (!std::filesystem::is_regular_file(path)) throw InputError(where + ": file not found");
  const JointMapFile map =
      options.joint_map_file.empty() ? JointMapFile{} : ReadJointMapFile(options.joint_map_file);

  internal::CheckGltfBounds(path, where);  // before assimp, which trusts some of them
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_ValidateDataStructure);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    throw InputError(where + ": cannot read: " + importer.GetErrorString());
  }
  if (scene->mNumMeshes == 0) throw InputError(where + ": contains no mesh");

  GatheredSkin gathered = GatherSkin(*scene, map, where, report);
  FinishWeights(&gathered, where);
  CompleteJoints(&gathered, where, report);

  // Units: an adult or child hand is 100-300 mm from wrist to middle fingertip.
  const double length = HandLength(gathered.mesh);
  double scale = 0.0;
  if (options.millimetres_per_unit) {
    scale = *options.millimetres_per_unit;
  } else if (map.millimetres_per_unit) {
    scale = *map.millimetres_per_unit;
  } else {
    for (const double candidate : {1.0, 10.0, 1000.0}) {
      if (length * candidate >= 60.0 && length * candidate <= 400.0) scale = candidate;
    }
    if (scale == 0.0) {
      throw InputError(where + ": cannot tell the units from a hand length of " +
                       std::to_string(length) + " file units (pass the units)");
    }
    report->units_detected = true;
  }
  report->millimetres_per_unit = scale;
  for (auto& vertex : gathered.mesh.vertices) vertex *= static_cast<float>(scale);
  for (auto& joint : gathered.mesh.joints) joint *= scale;

  Side side = Side::kRight;
  std::optional<Side> node_side;
  CollectSideHints(scene->mRootNode, &node_side);
  if (options.side) {
    side = *options.side;
  } else if (map.side) {
    side = *map.side;
  } else if (node_side) {
    side = *node_side;
  } else if (gathered.side_hint) {
    side = *gathered.side_hint;
  } else {
    report->warnings.push_back(where +
                               ": no left/right hint in the file's names; taken as a right "
                               "hand (pass the side if it is a left one)");
  }
  return BuildRig(std::move(gathered.mesh), side);
}

namespace {

std::string BoneName(const RigSaveOptions& options, int joint) {
  return options.bone_names[joint].empty() ? std::string(JointName(joint))
                                           : options.bone_names[joint];
}

bool IsWrittenJoint(const RigSaveOptions& options, int joint) {
  return options.tip_bones || !IsTipJoint(joint);
}

aiMatrix4x4 TranslationMatrix(const Eigen::Vector3d& translation) {
  aiMatrix4x4 matrix;
  matrix.a4 = static_cast<ai_real>(translation.x());
  matrix.b4 = static_cast<ai_real>(translation.y());
  matrix.c4 = static_cast<ai_real>(translation.z());
  return matrix;
}

void SetChildren(aiNode* node, const std::vector<aiNode*>& children) {
  if (children.empty()) return;
  node->mNumChildren = static_cast<unsigned>(children.size());
  node->mChildren = new aiNode*[children.size()];
  std::copy(children.begin(), children.end(), node->mChildren);
  for (aiNode* child : children) child->mParent = node;
}

// The node of `joint` and, in a hierarchy, its children; local translations in file
// units. In a flat skeleton every joint is placed relative to the skeleton node.
aiNode* MakeJointNode(const HandMesh& mesh, const RigSaveOptions& options, int joint) {
  auto* node = new aiNode(BoneName(options, joint));
  const int parent = JointParent(joint);
  const Eigen::Vector3d origin =
      options.flat_hierarchy || parent < 0 ? Eigen::Vector3d::Zero() : mesh.joints[parent];
  node->mTransformation =
      TranslationMatrix((mesh.joints[joint] - origin) / options.millimetres_per_unit);
  if (!options.flat_hierarchy) {
    std::vector<aiNode*> children;
    for (int child = 0; child < kNumJoints; ++child) {
      if (JointParent(child) == joint && IsWrittenJoint(options, child)) {
        children.push_back(MakeJointNode(mesh, options, child));
      }
    }
    SetChildren(node, children);
  }
  return node;
}

aiMesh* MakeSkinnedMesh(const HandMesh& mesh, const RigSaveOptions& options) {
  auto* out = new aiMesh();
  out->mName = "hand";
  out->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  out->mMaterialIndex = 0;
  out->mNumVertices = static_cast<unsigned>(mesh.vertices.size());
  out->mVertices = new aiVector3D[mesh.vertices.size()];
  const float units_per_mm = static_cast<float>(1.0 / options.millimetres_per_unit);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3f p = mesh.vertices[v] * units_per_mm;
    out->mVertices[v] = aiVector3D(p.x(), p.y(), p.z());
  }
  out->mNumFaces = static_cast<unsigned>(mesh.triangles.size());
  out->mFaces = new aiFace[mesh.triangles.size()];
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    aiFace& face = out->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) face.mIndices[k] = static_cast<unsigned>(mesh.triangles[f][k]);
  }
  std::array<std::vector<aiVertexWeight>, kNumJoints> weights;
  for (size_t v = 0; v < mesh.skin.size(); ++v) {
    for (int slot = 0; slot < 4; ++slot) {
      const float weight = mesh.skin[v].weights[slot];
      if (weight > 0.f) {
        weights[mesh.skin[v].joints[slot]].emplace_back(static_cast<unsigned>(v), weight);
      }
    }
  }
  std::vector<aiBone*> bones;
  for (int joint = 0; joint < kNumJoints; ++joint) {
    if (!IsWrittenJoint(options, joint)) continue;
    auto* bone = new aiBone();
    bone->mName = BoneName(options, joint);
    bone->mOffsetMatrix = TranslationMatrix(-mesh.joints[joint] / options.millimetres_per_unit);
    bone->mNumWeights = static_cast<unsigned>(weights[joint].size());
    if (!weights[joint].empty()) {
      bone->mWeights = new aiVertexWeight[weights[joint].size()];
      std::copy(weights[joint].begin(), weights[joint].end(), bone->mWeights);
    }
    bones.push_back(bone);
  }
  out->mNumBones = static_cast<unsigned>(bones.size());
  out->mBones = new aiBone*[bones.size()];
  std::copy(bones.begin(), bones.end(), out->mBones);
  return out;
}

}  // namespace

void SaveHandMesh(const HandMesh& mesh, Side side, const std::string& path,
                  const RigSaveOptions& options) {
  aiScene scene;
  scene.mRootNode = new aiNode(side == Side::kRight ? "handloop_right_hand" : "handloop_left_hand");
  auto* mesh_node = new aiNode("hand_mesh");
  mesh_node->mNumMeshes = 1;
  mesh_node->mMeshes = new unsigned[1]{0};
  std::vector<aiNode*> children = {mesh_node};
  if (options.flat_hierarchy) {
    auto* skeleton = new aiNode("skeleton");
    std::vector<aiNode*> joints;
    for (int joint = 0; joint < kNumJoints; ++joint) {
      if (IsWrittenJoint(options, joint)) joints.push_back(MakeJointNode(mesh, options, joint));
    }
    SetChildren(skeleton, joints);
    children.push_back(skeleton);
  } else {
    children.push_back(MakeJointNode(mesh, options, kForearm));
  }
  SetChildren(scene.mRootNode, children);
  scene.mNumMeshes = 1;
  scene.mMeshes = new aiMesh* [1] { MakeSkinnedMesh(mesh, options) };
  scene.mNumMaterials = 1;
  scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };

  // Written beside the target and renamed, so a reader never sees half a file.
  const std::string temporary = path + ".partial";
  Assimp::Exporter exporter;
  bool written = false;
  if (options.format == "glb2") {
    const aiExportDataBlob* blob = exporter.ExportToBlob(&scene, options.format);
    if (blob != nullptr && blob->next == nullptr) {
      std::string bytes(static_cast<const char*>(blob->data), blob->size);
      internal::ZeroUnreferencedGlbBytes(&bytes);
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      out.close();
      written = static_cast<bool>(out);
    }
  } else {
    written = exporter.Export(&scene, options.format, temporary) == aiReturn_SUCCESS;
  }
  if (!written) {
    std::remove(temporary.c_str());
    throw InputError("mesh '" + path + "': cannot write as " + options.format + ": " +
                     exporter.GetErrorString());
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::remove(temporary.c_str());
    throw InputError("mesh '" + path + "': cannot write: " + error.message());
  }
}

}  // namespace handloop::sim

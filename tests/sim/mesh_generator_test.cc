#include "sim/mesh_generator.h"

#include <gmock/gmock.h>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include "sim/input_error.h"

namespace handloop::sim {
namespace {

using ::testing::HasSubstr;

// Generating takes a noticeable fraction of a second, so tests share these meshes.
const HandMesh& DefaultRightHand() {
  static const HandMesh mesh = GenerateHandMesh(HandShape{}, Side::kRight);
  return mesh;
}

HandShape SmallShape() {
  HandShape shape;
  shape.length_mm = 150.0;
  shape.palm_width_mm = 70.0;
  return shape;
}

HandShape LargeShape() {
  HandShape shape;
  shape.length_mm = 215.0;
  shape.palm_width_mm = 100.0;
  return shape;
}

const HandMesh& SmallRightHand() {
  static const HandMesh mesh = GenerateHandMesh(SmallShape(), Side::kRight);
  return mesh;
}

const HandMesh& LargeRightHand() {
  static const HandMesh mesh = GenerateHandMesh(LargeShape(), Side::kRight);
  return mesh;
}

std::vector<const HandMesh*> AllShapes() {
  return {&DefaultRightHand(), &SmallRightHand(), &LargeRightHand()};
}

double SignedVolume(const HandMesh& mesh) {
  double six_volumes = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    six_volumes += mesh.vertices[t[0]].cast<double>().dot(
        mesh.vertices[t[1]].cast<double>().cross(mesh.vertices[t[2]].cast<double>()));
  }
  return six_volumes / 6.0;
}

// Distance from a point to a triangle (Ericson, Real-Time Collision Detection 5.1.5).
double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  }
  const double denominator = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denominator) + ac * (vc * denominator))).norm();
}

double DistanceToSurface(const HandMesh& mesh, const Eigen::Vector3d& point) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    nearest = std::min(nearest, PointTriangleDistance(point, mesh.vertices[t[0]].cast<double>(),
                                                      mesh.vertices[t[1]].cast<double>(),
                                                      mesh.vertices[t[2]].cast<double>()));
  }
  return nearest;
}

TEST(MeshGenerator, IsAClosedConsistentlyOrientedManifoldWithOutwardWinding) {
  for (const HandMesh* mesh : AllShapes()) {
    // Each directed edge exactly once and its reverse exactly once.
    std::map<std::pair<int, int>, int> directed_edges;
    for (const Eigen::Vector3i& t : mesh->triangles) {
      for (int corner = 0; corner < 3; ++corner) {
        ++directed_edges[{t[corner], t[(corner + 1) % 3]}];
      }
    }
    int bad_edges = 0;
    for (const auto& [edge, count] : directed_edges) {
      const auto reverse = directed_edges.find({edge.second, edge.first});
      if (count != 1 || reverse == directed_edges.end() || reverse->second != 1) ++bad_edges;
    }
    EXPECT_EQ(bad_edges, 0);
    EXPECT_GT(SignedVolume(*mesh), 0.0);
    // Every vertex is used.
    std::vector<bool> used(mesh->vertices.size(), false);
    for (const Eigen::Vector3i& t : mesh->triangles) {
      for (int corner = 0; corner < 3; ++corner) used[t[corner]] = true;
    }
    EXPECT_EQ(std::count(used.begin(), used.end(), false), 0);
  }
}

TEST(MeshGenerator, IsOneConnectedPiece) {
  for (const HandMesh* mesh : AllShapes()) {
    // Union-find over triangle edges: a finger cut off by a too coarse grid shows here.
    std::vector<int> parent(mesh->vertices.size());
    for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
    const auto find = [&parent](int v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    for (const Eigen::Vector3i& t : mesh->triangles) {
      parent[find(t[0])] = find(t[1]);
      parent[find(t[1])] = find(t[2]);
    }
    std::set<int> components;
    for (size_t i = 0; i < parent.size(); ++i) components.insert(find(static_cast<int>(i)));
    EXPECT_EQ(components.size(), 1u);
  }
}

TEST(MeshGenerator, HasNoDegenerateTriangles) {
  for (const HandMesh* mesh : AllShapes()) {
    double smallest_area = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3i& t : mesh->triangles) {
      ASSERT_NE(t[0], t[1]);
      ASSERT_NE(t[1], t[2]);
      ASSERT_NE(t[2], t[0]);
      const Eigen::Vector3d a = mesh->vertices[t[0]].cast<double>();
      const Eigen::Vector3d b = mesh->vertices[t[1]].cast<double>();
      const Eigen::Vector3d c = mesh->vertices[t[2]].cast<double>();
      smallest_area = std::min(smallest_area, 0.5 * (b - a).cross(c - a).norm());
    }
    EXPECT_GT(smallest_area, 1e-6);
  }
}

TEST(MeshGenerator, TriangleCountSuitsTheRenderer) {
  EXPECT_GE(DefaultRightHand().triangles.size(), 8000u);
  EXPECT_LE(DefaultRightHand().triangles.size(), 14000u);
  for (const HandMesh* mesh : AllShapes()) {
    EXPECT_GE(mesh->triangles.size(), 5000u);
    EXPECT_LE(mesh->triangles.size(), 30000u);
  }
}

TEST(MeshGenerator, EveryPartLabelOccurs) {
  for (const HandMesh* mesh : AllShapes()) {
    const std::vector<std::uint8_t> labels = VertexPartLabels(*mesh);
    std::map<int, int> counts;
    for (const std::uint8_t label : labels) ++counts[label];
    for (int label = 1; label <= kNumPartLabels; ++label) {
      EXPECT_GT(counts[label], 20) << PartName(label);
    }
    EXPECT_EQ(counts[kNotHand], 0);
  }
}

TEST(MeshGenerator, SkinInfluencesAreValid) {
  const HandMesh& mesh = DefaultRightHand();
  ASSERT_EQ(mesh.skin.size(), mesh.vertices.size());
  for (const SkinInfluences& skin : mesh.skin) {
    float total = 0.f;
    for (int slot = 0; slot < 4; ++slot) {
      const float weight = skin.weights[slot];
      EXPECT_GE(weight, 0.f);
      if (weight == 0.f) {
        EXPECT_EQ(skin.joints[slot], 0);
      } else {
        EXPECT_GE(skin.joints[slot], 0);
        EXPECT_LT(skin.joints[slot], kNumJoints);
        EXPECT_FALSE(IsTipJoint(skin.joints[slot])) << "tips have no bone";
      }
      if (slot > 0) {
        EXPECT_LE(weight, skin.weights[slot - 1]);
      }
      total += weight;
    }
    EXPECT_GT(skin.weights[0], 0.f);
    EXPECT_NEAR(total, 1.f, 1e-5f);
  }
}

TEST(MeshGenerator, SkinBlendsSmoothlyAcrossJoints) {
  // Vertices near the index PIP share their weight between the proximal and middle
  // phalanges; a vertex far from every joint of the index proximal phalanx has it alone.
  const HandMesh& mesh = DefaultRightHand();
  int blended_near_pip = 0;
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const double to_pip = (mesh.vertices[i].cast<double>() - mesh.joints[kIndexPip]).norm();
    const SkinInfluences& skin = mesh.skin[i];
    if (to_pip < 10.0 && skin.weights[1] > 0.2f) ++blended_near_pip;
  }
  EXPECT_GT(blended_near_pip, 10);
}

TEST(MeshGenerator, NeverWeightsOneFingerToAnother) {
  for (const HandMesh* mesh : AllShapes()) {
    for (const SkinInfluences& skin : mesh->skin) {
      std::set<int> fingers;
      for (int slot = 0; slot < 4; ++slot) {
        if (skin.weights[slot] > 0.f && JointFinger(skin.joints[slot]) >= 0) {
          fingers.insert(JointFinger(skin.joints[slot]));
        }
      }
      EXPECT_LE(fingers.size(), 1u);
    }
  }
}

TEST(MeshGenerator, IsBitwiseDeterministic) {
  const HandMesh again = GenerateHandMesh(HandShape{}, Side::kRight);
  const HandMesh& first = DefaultRightHand();
  ASSERT_EQ(again.vertices.size(), first.vertices.size());
  ASSERT_EQ(again.triangles.size(), first.triangles.size());
  EXPECT_EQ(std::memcmp(again.vertices.data(), first.vertices.data(),
                        first.vertices.size() * sizeof(Eigen::Vector3f)), 0);
  EXPECT_EQ(std::memcmp(again.triangles.data(), first.triangles.data(),
                        first.triangles.size() * sizeof(Eigen::Vector3i)), 0);
  for (size_t i = 0; i < first.skin.size(); ++i) {
    ASSERT_EQ(again.skin[i].joints, first.skin[i].joints);
    ASSERT_EQ(std::memcmp(again.skin[i].weights.data(), first.skin[i].weights.data(),
                          sizeof(first.skin[i].weights)), 0);
  }
  EXPECT_EQ(std::memcmp(again.joints.data(), first.joints.data(), sizeof(first.joints)), 0);
}

TEST(MeshGenerator, LeftHandIsTheMirrorOfTheRight) {
  const HandMesh& right = DefaultRightHand();
  const HandMesh left = GenerateHandMesh(HandShape{}, Side::kLeft);
  ASSERT_EQ(left.vertices.size(), right.vertices.size());
  ASSERT_EQ(left.triangles.size(), right.triangles.size());
  const auto as_tuple = [](const Eigen::Vector3f& v) { return std::make_tuple(v.x(), v.y(), v.z()); };
  std::vector<std::tuple<float, float, float>> mirrored_right, left_set;
  for (const Eigen::Vector3f& v : right.vertices) {
    mirrored_right.push_back(as_tuple(Eigen::Vector3f(-v.x(), v.y(), v.z())));
  }
  for (const Eigen::Vector3f& v : left.vertices) left_set.push_back(as_tuple(v));
  std::sort(mirrored_right.begin(), mirrored_right.end());
  std::sort(left_set.begin(), left_set.end());
  EXPECT_TRUE(mirrored_right == left_set);
  for (int joint = 0; joint < kNumJoints; ++joint) {
    EXPECT_EQ(left.joints[joint].x(), -right.joints[joint].x()) << JointName(joint);
    EXPECT_EQ(left.joints[joint].y(), right.joints[joint].y()) << JointName(joint);
  }
  // The thumb is on -x for a left hand, and the winding still points outward.
  EXPECT_LT(left.joints[kThumbTip].x(), 0.0);
  EXPECT_GT(right.joints[kThumbTip].x(), 0.0);
  EXPECT_GT(SignedVolume(left), 0.0);
}

TEST(MeshGenerator, LengthIsWristToMiddleFingertip) {
  for (const HandMesh* mesh : AllShapes()) {
    const double requested = mesh == &DefaultRightHand() ? HandShape{}.length_mm
                             : mesh == &SmallRightHand() ? SmallShape().length_mm
                                                         : LargeShape().length_mm;
    EXPECT_NEAR((mesh->joints[kMiddleTip] - mesh->joints[kWrist]).norm(), requested, 1.0);
    EXPECT_EQ(mesh->joints[kWrist], Eigen::Vector3d::Zero());
    // The farthest surface point from the wrist is the middle fingertip.
    size_t farthest = 0;
    for (size_t i = 1; i < mesh->vertices.size(); ++i) {
      if (mesh->vertices[i].squaredNorm() > mesh->vertices[farthest].squaredNorm()) farthest = i;
    }
    const Eigen::Vector3d far_point = mesh->vertices[farthest].cast<double>();
    EXPECT_NEAR(far_point.norm(), requested, 1.0);
    EXPECT_LT((far_point - mesh->joints[kMiddleTip]).norm(), 3.0);
  }
}

TEST(MeshGenerator, FollowsTheMeshFrame) {
  const HandMesh& mesh = DefaultRightHand();
  // Fingers along -y, forearm along +y, thumb on +x, index on the thumb side of the pinky.
  for (int finger = kIndex; finger <= kPinky; ++finger) {
    const int first = FingerFirstJoint(finger);
    EXPECT_LT(mesh.joints[first + 3].y(), mesh.joints[first].y()) << JointName(first);
  }
  EXPECT_GT(mesh.joints[kForearm].y(), HandShape{}.forearm_length_mm - 1e-9);
  EXPECT_GT(mesh.joints[kIndexMcp].x(), mesh.joints[kPinkyMcp].x());
  // The thumb leaves the index direction at 40 to 55 degrees.
  const Eigen::Vector3d index = (mesh.joints[kIndexTip] - mesh.joints[kIndexMcp]).normalized();
  const Eigen::Vector3d thumb = (mesh.joints[kThumbTip] - mesh.joints[kThumbMcp]).normalized();
  const double angle = std::acos(index.dot(thumb)) * 180.0 / 3.14159265358979;
  EXPECT_GT(angle, 40.0);
  EXPECT_LT(angle, 55.0);
}

TEST(MeshGenerator, KnuckleWidthIsThePalmWidth) {
  for (const HandShape& shape : {HandShape{}, SmallShape(), LargeShape()}) {
    const HandMesh& mesh = shape.length_mm == SmallShape().length_mm ? SmallRightHand()
                           : shape.length_mm == LargeShape().length_mm ? LargeRightHand()
                                                                       : DefaultRightHand();
    // Surface extent in x within a slice through the index and pinky knuckles, clear of
    // the thumb.
    double min_x = 0.0, max_x = 0.0;
    const double index_y = mesh.joints[kIndexMcp].y();
    const double pinky_y = mesh.joints[kPinkyMcp].y();
    for (const Eigen::Vector3f& v : mesh.vertices) {
      if (std::abs(v.y() - index_y) < 2.0 && v.x() > 0) max_x = std::max<double>(max_x, v.x());
      if (std::abs(v.y() - pinky_y) < 2.0 && v.x() < 0) min_x = std::min<double>(min_x, v.x());
    }
    EXPECT_NEAR(max_x - min_x, shape.palm_width_mm, 2.5);
  }
}

TEST(MeshGenerator, TipJointsLieOnTheSurface) {
  for (const HandMesh* mesh : AllShapes()) {
    for (int finger = 0; finger < kNumFingers; ++finger) {
      const int tip = FingerFirstJoint(finger) + 3;
      EXPECT_LT(DistanceToSurface(*mesh, mesh->joints[tip]), 0.5 * HandShape{}.voxel_mm)
          << JointName(tip);
    }
  }
}

TEST(MeshGenerator, SetShapeKeyParsesAndValidates) {
  HandShape shape;
  SetShapeKey("length_mm", "200", &shape);
  EXPECT_EQ(shape.length_mm, 200.0);
  SetShapeKey("ring_length_ratio", "1.1", &shape);
  EXPECT_EQ(shape.finger_length_ratio[kRing], 1.1);
  SetShapeKey("voxel_mm", "2.5e0", &shape);
  EXPECT_EQ(shape.voxel_mm, 2.5);

  const auto message = [&shape](std::string_view key, std::string_view value) {
    try {
      SetShapeKey(key, value, &shape);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("length_mm", "abc"), HasSubstr("'length_mm'"));
  EXPECT_THAT(message("length_mm", "abc"), HasSubstr("not a number"));
  EXPECT_THAT(message("length_mm", "185mm"), HasSubstr("not a number"));
  EXPECT_THAT(message("length_mm", ""), HasSubstr("not a number"));
  EXPECT_THAT(message("length_mm", "300"), HasSubstr("'length_mm': value 300 is outside [120, 260]"));
  EXPECT_THAT(message("palm_width_mm", "nan"), HasSubstr("outside"));
  EXPECT_THAT(message("pinky_length_ratio", "1e999"), HasSubstr("'pinky_length_ratio'"));
  EXPECT_THAT(message("lenght_mm", "185"), HasSubstr("unknown shape key 'lenght_mm'"));
  EXPECT_THAT(message("lenght_mm", "185"), HasSubstr("length_mm"));
  EXPECT_EQ(shape.length_mm, 200.0) << "a rejected value leaves the shape unchanged";
}

TEST(MeshGenerator, HelpListsEveryKey) {
  const std::string help = ShapeKeysHelp();
  for (const char* key : {"length_mm", "palm_width_mm", "finger_thickness", "thumb_length_ratio",
                          "index_length_ratio", "middle_length_ratio", "ring_length_ratio",
                          "pinky_length_ratio", "forearm_length_mm", "voxel_mm"}) {
    EXPECT_THAT(help, HasSubstr(key));
  }
  EXPECT_EQ(std::count(help.begin(), help.end(), '\n'), 10);
}

TEST(MeshGenerator, RejectsShapesOutsideTheRanges) {
  HandShape shape;
  shape.finger_thickness = 2.0;
  try {
    GenerateHandMesh(shape, Side::kRight);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("finger_thickness"));
  }
  shape = HandShape{};
  shape.finger_length_ratio[kThumb] = 0.1;
  EXPECT_THROW(GenerateHandMesh(shape, Side::kLeft), InputError);
}

}  // namespace
}  // namespace handloop::sim

#include "sim/mesh_generator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "sim/input_error.h"
#include "sim/internal/hand_skin_weights.h"
#include "sim/internal/signed_distance_hand.h"
#include "tests/sim/mesh_test_geometry.h"

namespace handloop::sim {
namespace {

using ::testing::HasSubstr;

struct GeneratedHand {
  std::string name;
  HandShape shape;
  HandMesh mesh;
};

HandShape ShapeOfSize(double length_mm, double palm_width_mm) {
  HandShape shape;
  shape.length_mm = length_mm;
  shape.palm_width_mm = palm_width_mm;
  return shape;
}

// Generating takes a tenth of a second, so the tests share these right hands.
const std::vector<GeneratedHand>& Hands() {
  static const std::vector<GeneratedHand> hands = [] {
    std::vector<GeneratedHand> generated;
    for (const auto& [name, shape] :
         {std::pair{"default", HandShape{}}, std::pair{"small", ShapeOfSize(150.0, 70.0)},
          std::pair{"large", ShapeOfSize(215.0, 100.0)}}) {
      generated.push_back({name, shape, GenerateHandMesh(shape, Side::kRight)});
    }
    return generated;
  }();
  return hands;
}

const HandMesh& DefaultRightHand() { return Hands()[0].mesh; }

Eigen::Vector3d Corner(const HandMesh& mesh, const Eigen::Vector3i& triangle, int corner) {
  return mesh.vertices[triangle[corner]].cast<double>();
}

double SignedVolume(const HandMesh& mesh) {
  double six_volumes = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    six_volumes += Corner(mesh, t, 0).dot(Corner(mesh, t, 1).cross(Corner(mesh, t, 2)));
  }
  return six_volumes / 6.0;
}

// Directed edges that occur more than once or lack their reverse.
int NonManifoldEdges(const HandMesh& mesh) {
  std::map<std::pair<int, int>, int> directed_edges;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int corner = 0; corner < 3; ++corner) ++directed_edges[{t[corner], t[(corner + 1) % 3]}];
  }
  int bad = 0;
  for (const auto& [edge, count] : directed_edges) {
    const auto reverse = directed_edges.find({edge.second, edge.first});
    if (count != 1 || reverse == directed_edges.end() || reverse->second != 1) ++bad;
  }
  return bad;
}

double DistanceToSurface(const HandMesh& mesh, const Eigen::Vector3d& point) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    nearest =
        std::min(nearest, testing::PointTriangleDistance(point, Corner(mesh, t, 0),
                                                         Corner(mesh, t, 1), Corner(mesh, t, 2)));
  }
  return nearest;
}

double FingerLength(const HandMesh& mesh, int finger) {
  const int first = FingerFirstJoint(finger);
  double length = 0.0;
  for (int joint = first; joint < first + 3; ++joint) {
    length += (mesh.joints[joint + 1] - mesh.joints[joint]).norm();
  }
  return length;
}

TEST(MeshGenerator, IsAClosedManifoldWithOutwardWindingAndNoDegenerateTriangles) {
  // One piece, too: a finger cut off by a too coarse grid would be a second piece.
  for (const GeneratedHand& hand : Hands()) {
    EXPECT_EQ(NonManifoldEdges(hand.mesh), 0) << hand.name;
    EXPECT_EQ(testing::ConnectedComponents(hand.mesh), 1) << hand.name;
    EXPECT_GT(SignedVolume(hand.mesh), 0.0) << hand.name;
    std::vector<bool> used(hand.mesh.vertices.size(), false);
    double smallest_area = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3i& t : hand.mesh.triangles) {
      ASSERT_TRUE(t[0] != t[1] && t[1] != t[2] && t[2] != t[0]) << hand.name;
      for (int corner = 0; corner < 3; ++corner) used[t[corner]] = true;
      const Eigen::Vector3d a = Corner(hand.mesh, t, 0);
      smallest_area =
          std::min(smallest_area,
                   0.5 * (Corner(hand.mesh, t, 1) - a).cross(Corner(hand.mesh, t, 2) - a).norm());
    }
    EXPECT_EQ(std::count(used.begin(), used.end(), false), 0) << hand.name << ": unused vertices";
    EXPECT_GT(smallest_area, 1e-6) << hand.name;
  }
}

TEST(MeshGenerator, HasTheTriangleCountAskedForWhateverTheShape) {
  // Many triangles on a small hand need a finer grid than voxel_mm, as does the stubby
  // hand; slender fingers on a coarse grid could lose their tips; crowded thick fingers
  // nearly touch, where careless simplification joins the two surfaces.
  HandShape stubby = ShapeOfSize(120.0, 55.0);
  stubby.finger_thickness = 1.6;
  stubby.finger_length_ratio.fill(0.7);
  stubby.forearm_length_mm = 20.0;
  stubby.voxel_mm = 4.0;
  HandShape slender = ShapeOfSize(260.0, 55.0);
  slender.finger_thickness = 0.6;
  slender.finger_length_ratio.fill(1.3);
  slender.voxel_mm = 4.0;
  HandShape crowded = ShapeOfSize(192.4, 61.4);
  crowded.finger_thickness = 1.5;
  crowded.finger_length_ratio = {1.17, 1.12, 1.08, 0.84, 1.04};
  crowded.forearm_length_mm = 54.4;
  crowded.voxel_mm = 2.24;
  std::vector<GeneratedHand> hands = Hands();
  for (const auto& [base, triangles] :
       {std::pair{HandShape{}, 6000}, std::pair{HandShape{}, 20000},
        std::pair{ShapeOfSize(150.0, 70.0), 20000}, std::pair{ShapeOfSize(215.0, 100.0), 6000},
        std::pair{ShapeOfSize(215.0, 100.0), 30000}, std::pair{stubby, 10000},
        std::pair{stubby, 30000}, std::pair{slender, 10000}, std::pair{crowded, 10000},
        std::pair{crowded, 5000}}) {
    HandShape shape = base;
    shape.triangles = triangles;
    hands.push_back({std::to_string(shape.length_mm) + " mm, " + std::to_string(triangles), shape,
                     GenerateHandMesh(shape, Side::kRight)});
  }
  for (const auto& [name, shape, mesh] : hands) {
    EXPECT_LE(mesh.triangles.size(), static_cast<size_t>(shape.triangles)) << name;
    EXPECT_GE(mesh.triangles.size(), static_cast<size_t>(0.97 * shape.triangles)) << name;
    EXPECT_EQ(NonManifoldEdges(mesh), 0) << name;
    EXPECT_EQ(testing::ConnectedComponents(mesh), 1) << name;
    EXPECT_GT(SignedVolume(mesh), 0.0) << name;
    for (int finger = 0; finger < kNumFingers; ++finger) {
      const int tip = FingerFirstJoint(finger) + 3;
      // A fingertip cut off by the grid would be millimetres away.
      EXPECT_LT(DistanceToSurface(mesh, mesh.joints[tip]), 1.0) << name << ": " << JointName(tip);
    }
    if (shape.length_mm == HandShape{}.length_mm) {
      // The default hand more or less finely: the volume barely changes.
      EXPECT_NEAR(SignedVolume(mesh) / SignedVolume(DefaultRightHand()), 1.0, 0.01) << name;
    }
  }
}

TEST(MeshGenerator, VoxelSizeSetsTheAccuracyNotTheTriangleCount) {
  // Mean distance of the triangle centres to the field's zero surface: a finer grid
  // gives the simplifier a truer surface to start from.
  std::vector<double> mean_errors;
  for (const double voxel : {1.2, 4.0}) {
    HandShape shape;
    shape.voxel_mm = voxel;
    const HandMesh mesh = GenerateHandMesh(shape, Side::kRight);
    EXPECT_LE(mesh.triangles.size(), 10000u) << voxel;
    EXPECT_GE(mesh.triangles.size(), 9700u) << voxel;
    const internal::SignedDistanceHand hand(shape);
    double total = 0.0;
    for (const Eigen::Vector3i& t : mesh.triangles) {
      total += std::abs(
          hand.Distance((Corner(mesh, t, 0) + Corner(mesh, t, 1) + Corner(mesh, t, 2)) / 3.0));
    }
    mean_errors.push_back(total / mesh.triangles.size());
  }
  EXPECT_LT(mean_errors[0], 0.05) << "millimetres";
  EXPECT_LT(mean_errors[0], 0.6 * mean_errors[1]);
}

TEST(MeshGenerator, EveryPartLabelOccurs) {
  for (const GeneratedHand& hand : Hands()) {
    std::map<int, int> counts;
    for (const std::uint8_t label : VertexPartLabels(hand.mesh)) ++counts[label];
    for (int label = 1; label <= kNumPartLabels; ++label) {
      EXPECT_GT(counts[label], 20) << hand.name << ": " << PartName(label);
    }
    EXPECT_EQ(counts[kNotHand], 0) << hand.name;
  }
}

TEST(MeshGenerator, SkinsEveryVertexFromTheField) {
  // The weights themselves are tested in signed_distance_hand_test.cc.
  for (const GeneratedHand& hand : Hands()) {
    const internal::SignedDistanceHand field(hand.shape);
    ASSERT_EQ(hand.mesh.skin.size(), hand.mesh.vertices.size()) << hand.name;
    for (size_t i = 0; i < hand.mesh.vertices.size(); ++i) {
      const SkinInfluences expected =
          internal::SkinInfluencesAt(field, hand.mesh.vertices[i].cast<double>());
      ASSERT_EQ(hand.mesh.skin[i].joints, expected.joints) << hand.name;
      ASSERT_EQ(hand.mesh.skin[i].weights, expected.weights) << hand.name;
    }
  }
}

TEST(MeshGenerator, IsBitwiseDeterministic) {
  const HandMesh again = GenerateHandMesh(HandShape{}, Side::kRight);
  const HandMesh& first = DefaultRightHand();
  ASSERT_EQ(again.vertices.size(), first.vertices.size());
  ASSERT_EQ(again.triangles.size(), first.triangles.size());
  EXPECT_EQ(std::memcmp(again.vertices.data(), first.vertices.data(),
                        first.vertices.size() * sizeof(Eigen::Vector3f)),
            0);
  EXPECT_EQ(std::memcmp(again.triangles.data(), first.triangles.data(),
                        first.triangles.size() * sizeof(Eigen::Vector3i)),
            0);
  for (size_t i = 0; i < first.skin.size(); ++i) {
    ASSERT_EQ(again.skin[i].joints, first.skin[i].joints);
    ASSERT_EQ(std::memcmp(again.skin[i].weights.data(), first.skin[i].weights.data(),
                          sizeof(first.skin[i].weights)),
              0);
  }
  EXPECT_EQ(std::memcmp(again.joints.data(), first.joints.data(), sizeof(first.joints)), 0);
}

TEST(MeshGenerator, LeftHandIsTheMirrorOfTheRight) {
  const HandMesh& right = DefaultRightHand();
  const HandMesh left = GenerateHandMesh(HandShape{}, Side::kLeft);
  ASSERT_EQ(left.vertices.size(), right.vertices.size());
  ASSERT_EQ(left.triangles.size(), right.triangles.size());
  using Point = std::tuple<float, float, float>;
  std::vector<Point> mirrored_right, left_points;
  for (const Eigen::Vector3f& v : right.vertices) mirrored_right.emplace_back(-v.x(), v.y(), v.z());
  for (const Eigen::Vector3f& v : left.vertices) left_points.emplace_back(v.x(), v.y(), v.z());
  std::sort(mirrored_right.begin(), mirrored_right.end());
  std::sort(left_points.begin(), left_points.end());
  EXPECT_TRUE(mirrored_right == left_points);
  for (int joint = 0; joint < kNumJoints; ++joint) {
    EXPECT_EQ(left.joints[joint], Eigen::Vector3d(-right.joints[joint].x(), right.joints[joint].y(),
                                                  right.joints[joint].z()))
        << JointName(joint);
  }
  // The thumb is on -x for a left hand, and the winding still points outward.
  EXPECT_LT(left.joints[kThumbTip].x(), 0.0);
  EXPECT_GT(right.joints[kThumbTip].x(), 0.0);
  EXPECT_GT(SignedVolume(left), 0.0);
  EXPECT_EQ(NonManifoldEdges(left), 0);
}

TEST(MeshGenerator, LengthIsWristToMiddleFingertip) {
  for (const GeneratedHand& hand : Hands()) {
    const HandMesh& mesh = hand.mesh;
    const double length = hand.shape.length_mm;
    EXPECT_EQ(mesh.joints[kWrist], Eigen::Vector3d::Zero()) << hand.name;
    EXPECT_NEAR((mesh.joints[kMiddleTip] - mesh.joints[kWrist]).norm(), length, 1.0) << hand.name;
    // The farthest surface point from the wrist is the middle fingertip.
    const auto farthest = std::max_element(
        mesh.vertices.begin(), mesh.vertices.end(),
        [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return a.norm() < b.norm(); });
    EXPECT_NEAR(farthest->norm(), length, 0.5) << hand.name;
    EXPECT_LT((farthest->cast<double>() - mesh.joints[kMiddleTip]).norm(), 2.0) << hand.name;
  }
}

TEST(MeshGenerator, KnucklesSpanThePalmWidth) {
  for (const GeneratedHand& hand : Hands()) {
    // Surface extent in x level with the index and pinky knuckles, clear of the thumb.
    double most_radial = 0.0, most_ulnar = 0.0;
    for (const Eigen::Vector3f& v : hand.mesh.vertices) {
      if (std::abs(v.y() - hand.mesh.joints[kIndexMcp].y()) < 2.0 && v.x() > 0) {
        most_radial = std::max<double>(most_radial, v.x());
      }
      if (std::abs(v.y() - hand.mesh.joints[kPinkyMcp].y()) < 2.0 && v.x() < 0) {
        most_ulnar = std::min<double>(most_ulnar, v.x());
      }
    }
    EXPECT_NEAR(most_radial - most_ulnar, hand.shape.palm_width_mm, 1.0) << hand.name;
  }
}

TEST(MeshGenerator, FollowsTheMeshFrame) {
  const HandMesh& mesh = DefaultRightHand();
  // Fingers along -y, forearm along +y, thumb on +x, index on the thumb side of the pinky.
  for (int finger = kIndex; finger <= kPinky; ++finger) {
    const int first = FingerFirstJoint(finger);
    EXPECT_LT(mesh.joints[first + 3].y(), mesh.joints[first].y() - 40.0) << JointName(first);
  }
  EXPECT_DOUBLE_EQ(mesh.joints[kForearm].y(), HandShape{}.forearm_length_mm);
  EXPECT_GT(mesh.joints[kIndexMcp].x(), mesh.joints[kPinkyMcp].x());
  // The thumb leaves the index direction at 40 to 55 degrees and leans toward the palm
  // side (-z).
  const Eigen::Vector3d index = (mesh.joints[kIndexTip] - mesh.joints[kIndexMcp]).normalized();
  const Eigen::Vector3d thumb = (mesh.joints[kThumbTip] - mesh.joints[kThumbMcp]).normalized();
  const double angle_degrees = std::acos(index.dot(thumb)) * 180.0 / 3.14159265358979;
  EXPECT_GT(angle_degrees, 40.0);
  EXPECT_LT(angle_degrees, 55.0);
  EXPECT_LT(mesh.joints[kThumbTip].z(), 0.0);
}

TEST(MeshGenerator, FingerLengthRatiosScaleTheirFingerOnly) {
  HandShape coarse;
  coarse.voxel_mm = 4.0;  // joints do not depend on the grid; keep this test quick
  HandShape longer_ring = coarse;
  longer_ring.finger_length_ratio[kRing] = 1.2;
  const HandMesh reference = GenerateHandMesh(coarse, Side::kRight);
  const HandMesh changed = GenerateHandMesh(longer_ring, Side::kRight);
  EXPECT_NEAR(FingerLength(changed, kRing), 1.2 * FingerLength(reference, kRing), 1e-9);
  for (const int finger : {kThumb, kIndex, kMiddle, kPinky}) {
    EXPECT_NEAR(FingerLength(changed, finger), FingerLength(reference, finger), 1e-9);
  }
}

TEST(MeshGenerator, TipJointsLieOnTheSurface) {
  for (const GeneratedHand& hand : Hands()) {
    for (int finger = 0; finger < kNumFingers; ++finger) {
      const int tip = FingerFirstJoint(finger) + 3;
      EXPECT_LT(DistanceToSurface(hand.mesh, hand.mesh.joints[tip]), 0.5)
          << hand.name << ": " << JointName(tip);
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
  SetShapeKey("triangles", "12000", &shape);
  EXPECT_EQ(shape.triangles, 12000);

  const auto error_message = [&shape](std::string_view key, std::string_view value) {
    try {
      SetShapeKey(key, value, &shape);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_message("length_mm", "abc"),
            "shape key 'length_mm': value 'abc' is not a number");
  EXPECT_THAT(error_message("length_mm", "185mm"), HasSubstr("not a number"));
  EXPECT_THAT(error_message("length_mm", " 185"), HasSubstr("not a number"));
  EXPECT_THAT(error_message("length_mm", ""), HasSubstr("not a number"));
  EXPECT_EQ(error_message("length_mm", "300"),
            "shape key 'length_mm': value 300 is outside [120, 260]");
  EXPECT_THAT(error_message("palm_width_mm", "nan"),
              HasSubstr("'palm_width_mm': value nan is outside"));
  EXPECT_THAT(error_message("pinky_length_ratio", "1e999"), HasSubstr("'pinky_length_ratio'"));
  EXPECT_THAT(error_message("lenght_mm", "185"),
              HasSubstr("unknown shape key 'lenght_mm' (valid: "));
  EXPECT_THAT(error_message("lenght_mm", "185"), HasSubstr("length_mm"));
  EXPECT_EQ(error_message("triangles", "1.5e4"),
            "shape key 'triangles': value '1.5e4' is not an integer");
  EXPECT_THAT(error_message("triangles", "12000.0"), HasSubstr("not an integer"));
  EXPECT_THAT(error_message("triangles", "many"), HasSubstr("not an integer"));
  EXPECT_EQ(error_message("triangles", "4000"),
            "shape key 'triangles': value 4000 is outside [5000, 30000]");
  EXPECT_THAT(error_message("triangles", "-20000"), HasSubstr("is outside [5000, 30000]"));
  EXPECT_THAT(error_message("triangles", "99999999999"), HasSubstr("is outside [5000, 30000]"));
  EXPECT_EQ(shape.length_mm, 200.0) << "a rejected value leaves the shape unchanged";
  EXPECT_EQ(shape.triangles, 12000);
}

TEST(MeshGenerator, HelpListsEveryKeyWithItsRange) {
  const std::string help = ShapeKeysHelp();
  for (const char* key :
       {"length_mm [120, 260]", "palm_width_mm [55, 120]", "finger_thickness [0.6, 1.6]",
        "thumb_length_ratio [0.7, 1.3]", "index_length_ratio", "middle_length_ratio",
        "ring_length_ratio", "pinky_length_ratio", "forearm_length_mm [20, 150]",
        "voxel_mm [0.8, 4]", "triangles [5000, 30000]"}) {
    EXPECT_THAT(help, HasSubstr(key));
  }
  EXPECT_THAT(help, HasSubstr("default 10000"));
  EXPECT_EQ(std::count(help.begin(), help.end(), '\n'), 11);
}

TEST(MeshGenerator, RejectsShapesOutsideTheRanges) {
  HandShape shape;
  shape.finger_thickness = 2.0;
  try {
    GenerateHandMesh(shape, Side::kRight);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("'finger_thickness': value 2 is outside [0.6, 1.6]"));
  }
  shape = HandShape{};
  shape.finger_length_ratio[kThumb] = 0.1;
  EXPECT_THROW(GenerateHandMesh(shape, Side::kLeft), InputError);
  shape = HandShape{};
  shape.voxel_mm = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(GenerateHandMesh(shape, Side::kRight), InputError);
  shape = HandShape{};
  shape.triangles = 100;
  EXPECT_THROW(GenerateHandMesh(shape, Side::kRight), InputError);
}

}  // namespace
}  // namespace handloop::sim

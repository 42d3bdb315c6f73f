#include "sim/internal/signed_distance_hand.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <tuple>
#include <vector>

#include "sim/internal/hand_skin_weights.h"
#include "sim/mesh_generator.h"
#include "tests/sim/mesh_test_geometry.h"

namespace handloop::sim::internal {
namespace {

// A fixed pseudo-random number in [0, 1) for each integer (a hash: no generator state,
// no implementation-defined distribution).
double Hash01(unsigned int key) {
  key ^= key >> 16;
  key *= 0x7feb352du;
  key ^= key >> 15;
  key *= 0x846ca68bu;
  key ^= key >> 16;
  return key / 4294967296.0;
}

Eigen::Vector3d PointInBox(const Eigen::AlignedBox3d& box, unsigned int index) {
  const Eigen::Vector3d unit(Hash01(3 * index), Hash01(3 * index + 1), Hash01(3 * index + 2));
  return box.min() + unit.cwiseProduct(box.sizes());
}

TEST(SignedDistanceHand, RoundConeIsTheDistanceToItsSweptSpheres) {
  // Outside it, a round cone is the union of the spheres swept along its axis with a
  // linearly changing radius, so its distance is the smallest distance to one of them.
  const RoundCone cone{{1.0, -2.0, 0.5}, {4.0, -30.0, 3.0}, 9.0, 6.5};
  const Eigen::AlignedBox3d around(Eigen::Vector3d(-20, -50, -20), Eigen::Vector3d(25, 20, 25));
  int outside = 0;
  for (unsigned int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d point = PointInBox(around, i);
    double swept = std::numeric_limits<double>::infinity();
    for (int step = 0; step <= 10000; ++step) {
      const double t = step / 10000.0;
      swept = std::min(swept, (point - (cone.start + t * (cone.end - cone.start))).norm() -
                                  (cone.start_radius + t * (cone.end_radius - cone.start_radius)));
    }
    if (swept <= 0.0) continue;
    ++outside;
    ASSERT_NEAR(RoundConeDistance(cone, point), swept, 1e-4) << point.transpose();
  }
  EXPECT_GT(outside, 500);
}

TEST(SignedDistanceHand, SmoothMinRoundsOnlyNearTheCrease) {
  EXPECT_EQ(SmoothMin(3.0, 7.0, 2.0), 3.0);
  EXPECT_EQ(SmoothMin(7.0, 3.0, 2.0), 3.0);
  EXPECT_DOUBLE_EQ(SmoothMin(5.0, 5.0, 2.0), 5.0 - 0.5);  // a quarter blend radius
  EXPECT_LT(SmoothMin(5.0, 5.5, 2.0), 5.0);
  EXPECT_EQ(SmoothStep(1.0, 3.0, 0.0), 0.0);
  EXPECT_EQ(SmoothStep(1.0, 3.0, 2.0), 0.5);
  EXPECT_EQ(SmoothStep(1.0, 3.0, 4.0), 1.0);
}

TEST(SignedDistanceHand, IsInsideAlongTheBonesAndZeroAtTheTips) {
  const SignedDistanceHand hand{HandShape{}};
  const auto& joints = hand.joints();
  for (int finger = 0; finger < kNumFingers; ++finger) {
    const int first = FingerFirstJoint(finger);
    for (int joint = first; joint < first + 3; ++joint) {
      EXPECT_LT(hand.Distance(0.5 * (joints[joint] + joints[joint + 1])), -3.0) << joint;
    }
    EXPECT_NEAR(hand.Distance(joints[first + 3]), 0.0, 1e-9) << "tip " << first + 3;
  }
  EXPECT_LT(hand.Distance(joints[kWrist]), -10.0);
}

TEST(SignedDistanceHand, BoundsHoldTheWholeSurface) {
  for (const double thickness : {0.6, 1.6}) {
    HandShape shape;
    shape.finger_thickness = thickness;
    const SignedDistanceHand hand(shape);
    const Eigen::AlignedBox3d bounds = hand.Bounds();
    // Points on the faces of the bounds are all outside.
    for (unsigned int i = 0; i < 6000; ++i) {
      Eigen::Vector3d point = PointInBox(bounds, i);
      const int axis = i % 3;
      point[axis] = (i / 3) % 2 ? bounds.max()[axis] : bounds.min()[axis];
      ASSERT_GT(hand.Distance(point), 0.0) << point.transpose();
    }
  }
}

TEST(SignedDistanceHand, OverstatesNoDistanceByMoreThanTheSamplerAllows) {
  // The isosurface sampler gives a whole block of the grid its centre's value when the
  // field there exceeds 1.5 times the block's half-diagonal, which keeps the surface
  // out of the block only if the field is at most 1.5 times the true distance. The
  // palm slab and the approximate forearm ellipse are not exact distances; the widest
  // forearm comes closest (up to about 1.4, deep inside it). The true distance here is to a
  // generated mesh, within about 0.2 mm of the surface.
  for (const double width : {55.0, 120.0}) {
    HandShape shape;
    shape.palm_width_mm = width;
    const SignedDistanceHand hand(shape);
    const HandMesh mesh = GenerateHandMesh(shape, Side::kRight);
    Eigen::AlignedBox3d around = hand.Bounds();
    around.min().array() -= 20.0;
    around.max().array() += 20.0;
    int checked = 0;
    for (unsigned int i = 0; checked < 300; ++i) {
      const Eigen::Vector3d point = PointInBox(around, i);
      const double field = std::abs(hand.Distance(point));
      if (field < 2.0 || field > 40.0) continue;
      ++checked;
      double distance = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3i& t : mesh.triangles) {
        distance = std::min(
            distance, testing::PointTriangleDistance(point, mesh.vertices[t[0]].cast<double>(),
                                                     mesh.vertices[t[1]].cast<double>(),
                                                     mesh.vertices[t[2]].cast<double>()));
      }
      ASSERT_LT(field, 1.5 * (distance + 0.2)) << width << ": " << point.transpose();
    }
  }
}

// Skin weights (hand_skin_weights.h), at the vertices of generated meshes.

struct SkinnedSurface {
  const char* name;
  HandShape shape;
  std::vector<Eigen::Vector3d> points;
  std::vector<SkinInfluences> skin;
};

const std::vector<SkinnedSurface>& SkinnedSurfaces() {
  static const std::vector<SkinnedSurface> surfaces = [] {
    std::vector<SkinnedSurface> made;
    for (const auto& [name, length, width] :
         {std::tuple{"default", 185.0, 85.0}, std::tuple{"small", 150.0, 70.0},
          std::tuple{"large", 215.0, 100.0}}) {
      SkinnedSurface surface{name, HandShape{}, {}, {}};
      surface.shape.length_mm = length;
      surface.shape.palm_width_mm = width;
      const SignedDistanceHand hand(surface.shape);
      for (const Eigen::Vector3f& v : GenerateHandMesh(surface.shape, Side::kRight).vertices) {
        surface.points.push_back(v.cast<double>());
        surface.skin.push_back(SkinInfluencesAt(hand, surface.points.back()));
      }
      made.push_back(std::move(surface));
    }
    return made;
  }();
  return surfaces;
}

TEST(SignedDistanceHandSkin, InfluencesAreValid) {
  for (const SkinnedSurface& surface : SkinnedSurfaces()) {
    for (const SkinInfluences& skin : surface.skin) {
      float total = 0.f;
      for (int slot = 0; slot < 4; ++slot) {
        const float weight = skin.weights[slot];
        ASSERT_GE(weight, 0.f);
        if (weight == 0.f) {
          ASSERT_EQ(skin.joints[slot], 0) << "unused slots name joint 0";
        } else {
          ASSERT_GE(skin.joints[slot], 0);
          ASSERT_LT(skin.joints[slot], kNumJoints);
          ASSERT_FALSE(IsTipJoint(skin.joints[slot])) << "tips have no bone";
        }
        if (slot > 0) {
          ASSERT_LE(weight, skin.weights[slot - 1]) << "sorted by decreasing weight";
          if (weight > 0.f) {
            ASSERT_NE(skin.joints[slot], skin.joints[slot - 1]) << "one slot per joint";
          }
        }
        total += weight;
      }
      ASSERT_GT(skin.weights[0], 0.f);
      ASSERT_NEAR(total, 1.f, 1e-5f);
    }
  }
}

TEST(SignedDistanceHandSkin, BlendsAcrossJointsAndIsRigidBetweenThem) {
  const SkinnedSurface& surface = SkinnedSurfaces()[0];
  const SignedDistanceHand hand(surface.shape);
  const auto& joints = hand.joints();
  int blended_near_pip = 0;
  int rigid_mid_phalanx = 0;
  const Eigen::Vector3d middle_of_proximal = 0.5 * (joints[kIndexMcp] + joints[kIndexPip]);
  for (size_t i = 0; i < surface.points.size(); ++i) {
    const SkinInfluences& skin = surface.skin[i];
    if ((surface.points[i] - joints[kIndexPip]).norm() < 10.0 && skin.weights[1] > 0.2f) {
      ++blended_near_pip;
      EXPECT_TRUE((skin.joints[0] == kIndexMcp && skin.joints[1] == kIndexPip) ||
                  (skin.joints[0] == kIndexPip && skin.joints[1] == kIndexMcp));
    }
    if ((surface.points[i] - middle_of_proximal).norm() < 11.0) {
      EXPECT_EQ(skin.joints[0], kIndexMcp);
      if (skin.weights[0] == 1.f) ++rigid_mid_phalanx;
    }
  }
  EXPECT_GT(blended_near_pip, 10);
  EXPECT_GT(rigid_mid_phalanx, 10);
}

TEST(SignedDistanceHandSkin, NeverWeightsOneFingerToAnother) {
  for (const SkinnedSurface& surface : SkinnedSurfaces()) {
    for (const SkinInfluences& skin : surface.skin) {
      std::set<int> fingers;
      for (int slot = 0; slot < 4; ++slot) {
        if (skin.weights[slot] > 0.f && JointFinger(skin.joints[slot]) >= 0) {
          fingers.insert(JointFinger(skin.joints[slot]));
        }
      }
      ASSERT_LE(fingers.size(), 1u) << surface.name;
    }
  }
}

TEST(SignedDistanceHandSkin, FollowsTheNearestBone) {
  const SignedDistanceHand hand{HandShape{}};
  const auto& joints = hand.joints();
  // Halfway along each finger's middle bone, on its side: that bone alone.
  for (int finger = 0; finger < kNumFingers; ++finger) {
    const int bone = FingerFirstJoint(finger) + 1;
    const Eigen::Vector3d middle = 0.5 * (joints[bone] + joints[bone + 1]);
    const Eigen::Vector3d outward =
        (joints[bone + 1] - joints[bone]).cross(Eigen::Vector3d::UnitZ()).normalized();
    double step = 0.0;  // walk out to the surface
    while (hand.Distance(middle + step * outward) < 0.0) step += 0.01;
    const SkinInfluences skin = SkinInfluencesAt(hand, middle + step * outward);
    EXPECT_EQ(skin.joints[0], bone) << finger;
    EXPECT_EQ(skin.weights[0], 1.f) << finger;
  }
}

}  // namespace
}  // namespace handloop::sim::internal

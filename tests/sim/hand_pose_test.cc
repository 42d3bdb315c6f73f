#include "sim/hand_pose.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <vector>

#include "sim/hand_rig.h"
#include "sim/hand_skeleton.h"
#include "sim/input_error.h"
#include "sim/mesh_generator.h"
#include "sim/skinning.h"

namespace handloop::sim {
namespace {

using ::testing::HasSubstr;

std::string InputErrorMessage(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(HandPose, DofNamesAreUniqueAndFindable) {
  for (int dof = 0; dof < kNumDofs; ++dof) EXPECT_EQ(FindDof(GetDofInfo(dof).name), dof);
  EXPECT_EQ(GetDofInfo(*FindDof("index_mcp_flex")).joint, kIndexMcp);
  EXPECT_EQ(GetDofInfo(*FindDof("pinky_dip_flex")).joint, kPinkyDip);
  EXPECT_EQ(FlexionDof(kThumbIp), *FindDof("thumb_ip_flex"));
  EXPECT_EQ(AbductionDof(kIndexPip), -1);
  EXPECT_FALSE(FindDof("index_mcp_twist"));
}

TEST(HandPose, EveryJointAngleHasAFiniteAnatomicalRangeAroundZero) {
  for (int dof = kNumGlobalDofs; dof < kNumDofs; ++dof) {
    const DofInfo& info = GetDofInfo(dof);
    EXPECT_LT(info.lower, 0.0) << info.name;
    EXPECT_GT(info.upper, 0.0) << info.name;
    EXPECT_LT(info.upper, M_PI) << info.name;
  }
}

TEST(HandPose, AllNamedPosesExistAndAreWithinLimits) {
  for (const char* name : {"open", "fist", "point", "pinch", "v_sign", "count_1", "count_2",
                           "count_3", "count_4", "count_5", "tiger_grasp"}) {
    const std::optional<HandPose> pose = FindNamedPose(name);
    ASSERT_TRUE(pose.has_value()) << name;
    EXPECT_NO_THROW(CheckWithinLimits(*pose, name));
  }
  EXPECT_NE(FindNamedPose("fist")->dofs, FindNamedPose("open")->dofs);
}

// How deep (mm) the thumb's skin sinks into the four fingers' skin on the default
// mesh posed in `pose`: for every thumb vertex, the distance behind the tangent plane
// of the nearest finger vertex (the plane of its area-weighted normal), the largest;
// negative when the thumb stays clear of the fingers (minus the smallest gap).
double ThumbPenetrationMm(const HandPose& pose) {
  static const HandRig rig = BuildRig(GenerateHandMesh(HandShape(), Side::kRight), Side::kRight);
  const std::size_t count = rig.mesh.vertices.size();
  std::vector<float> xyz(3 * count);
  SkinVertices(rig, PoseSkeleton(rig, pose), xyz.data());
  const auto vertex = [&xyz](int i) {
    return Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  };
  std::vector<Eigen::Vector3d> normals(count, Eigen::Vector3d::Zero());
  for (const Eigen::Vector3i& t : rig.mesh.triangles) {
    const Eigen::Vector3d n = (vertex(t[1]) - vertex(t[0])).cross(vertex(t[2]) - vertex(t[0]));
    for (int k = 0; k < 3; ++k) normals[t[k]] += n;
  }
  // The thumb's phalanges against the fingers' middle and distal phalanges (the
  // vertices' dominant skin joint), away from the webs where the skins join.
  const auto dominant = [](std::size_t i) {
    const SkinInfluences& skin = rig.mesh.skin[i];
    return skin
        .joints[std::max_element(skin.weights.begin(), skin.weights.end()) - skin.weights.begin()];
  };
  std::vector<int> thumb, fingers;
  for (std::size_t i = 0; i < count; ++i) {
    const int joint = dominant(i);
    if (joint >= kThumbMcp && joint <= kThumbTip) thumb.push_back(static_cast<int>(i));
    for (int pip : {kIndexPip, kMiddlePip, kRingPip, kPinkyPip}) {
      if (joint >= pip && joint <= pip + 2) fingers.push_back(static_cast<int>(i));
    }
  }
  double deepest = -1e9;
  for (int i : thumb) {
    const Eigen::Vector3d p = vertex(i);
    int nearest = fingers.front();
    for (int j : fingers) {
      if ((vertex(j) - p).squaredNorm() < (vertex(nearest) - p).squaredNorm()) nearest = j;
    }
    const double behind = -(p - vertex(nearest)).dot(normals[nearest].normalized());
    deepest = std::max(deepest, behind);
  }
  return deepest;
}

// The thumb of the fist and count_1 (folded over a curled middle finger) rests on the
// fingers instead of inside them: a physically possible ground truth (the tracker's
// collision term fires on interpenetration). Both sank 6.4 mm before. The other poses
// with a folded thumb are printed (clear of the fingers).
TEST(HandPose, FoldedThumbRestsOnTheCurledFingersWithoutSinkingIn) {
  for (const char* name : {"fist", "count_1"}) {
    const double depth = ThumbPenetrationMm(*FindNamedPose(name));
    EXPECT_LE(depth, 1.5) << name;   // at most skin pressed flat
    EXPECT_GE(depth, -2.0) << name;  // touching: the thumb lies on the fingers
  }
  for (const char* name : {"count_2", "count_3", "v_sign", "pinch"}) {
    std::cout << name << ": thumb " << ThumbPenetrationMm(*FindNamedPose(name))
              << " mm into the fingers\n";
  }
}

TEST(HandPose, GlobalTransformRoundTripsThroughEulerAngles) {
  HandPose pose;
  pose.dofs = {10, -20, 400, 0.3, -0.7, 1.9};
  const Eigen::Isometry3d transform = pose.GlobalTransform();
  HandPose copy;
  copy.SetGlobalTransform(transform);
  EXPECT_TRUE(copy.GlobalTransform().isApprox(transform, 1e-12));
  // R = Rz Ry Rx: a pure rx rotates y toward z.
  EXPECT_TRUE((EulerXyzToMatrix(M_PI / 2, 0, 0) * Eigen::Vector3d::UnitY())
                  .isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
}

TEST(HandPose, SetDofFromTextUsesDegreesAndRefusesBadInput) {
  HandPose pose;
  SetDofFromText("index_pip_flex", "90", &pose);
  EXPECT_NEAR(pose.dofs[*FindDof("index_pip_flex")], M_PI / 2, 1e-12);
  SetDofFromText("global_tz", "350", &pose);
  EXPECT_EQ(pose.dofs[2], 350.0);
  EXPECT_THAT(InputErrorMessage([&] { SetDofFromText("index_pip_flex", "170", &pose); }),
              HasSubstr("outside its limits"));
  EXPECT_THAT(InputErrorMessage([&] { SetDofFromText("index_pip_flex", "9o", &pose); }),
              HasSubstr("not a number"));
  EXPECT_THAT(InputErrorMessage([&] { SetDofFromText("index_knuckle", "1", &pose); }),
              HasSubstr("unknown DOF 'index_knuckle'"));
  EXPECT_THAT(InputErrorMessage([] { NamedPoseOrThrow("thumbs_up"); }),
              HasSubstr("unknown pose 'thumbs_up'"));
}

TEST(HandPose, CheckWithinLimitsNamesTheDof) {
  HandPose nan_rotation;
  nan_rotation.dofs[4] = std::nan("");
  EXPECT_THAT(InputErrorMessage([&] { CheckWithinLimits(nan_rotation, "frame 2"); }),
              HasSubstr("'global_ry'"));
  HandPose pose;
  pose.dofs[*FindDof("ring_dip_flex")] = 3.0;
  EXPECT_THAT(InputErrorMessage([&] { CheckWithinLimits(pose, "frame 7"); }),
              HasSubstr("frame 7: DOF 'ring_dip_flex'"));
}

}  // namespace
}  // namespace handloop::sim

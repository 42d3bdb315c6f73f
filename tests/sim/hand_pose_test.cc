#include "sim/hand_pose.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "sim/hand_skeleton.h"
#include "sim/input_error.h"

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

#include "sim/hand_skeleton.h"

#include <gtest/gtest.h>

#include <set>

namespace handloop::sim {
namespace {

TEST(HandSkeleton, NamesRoundTripAndAreUnique) {
  std::set<std::string_view> names;
  for (int joint = 0; joint < kNumJoints; ++joint) {
    const std::string_view name = JointName(joint);
    ASSERT_FALSE(name.empty());
    EXPECT_TRUE(names.insert(name).second) << name;
    EXPECT_EQ(FindJoint(name), joint);
  }
  EXPECT_FALSE(FindJoint("index_knuckle").has_value());
}

TEST(HandSkeleton, ParentsFormATreeRootedAtTheForearm) {
  for (int joint = 1; joint < kNumJoints; ++joint) {
    int steps = 0;
    for (int j = joint; j != kForearm; j = JointParent(j)) {
      ASSERT_GE(j, 0);
      ASSERT_LT(++steps, kNumJoints);
    }
  }
  EXPECT_EQ(JointParent(kForearm), -1);
  EXPECT_EQ(JointParent(kIndexMcp), kWrist);
  EXPECT_EQ(JointParent(kThumbCmc), kWrist);
  EXPECT_EQ(JointParent(kPinkyDip), kPinkyPip);
}

TEST(HandSkeleton, KeypointOrderIsTheCommonOne) {
  // Keypoint k is joint k + 1: 0 wrist, 4 thumb tip, 8 index tip, ..., 20 pinky tip.
  EXPECT_EQ(kWrist, 0 + 1);
  for (int finger = 0; finger < kNumFingers; ++finger) {
    EXPECT_TRUE(IsTipJoint(FingerFirstJoint(finger) + 3));
    EXPECT_EQ(FingerFirstJoint(finger) + 3, 4 * (finger + 1) + 1);
  }
}

TEST(HandSkeleton, EveryPartLabelIsUsedByABone) {
  std::set<int> labels;
  for (int joint = 0; joint < kNumJoints; ++joint) {
    if (!IsTipJoint(joint)) labels.insert(JointPart(joint));
  }
  EXPECT_EQ(labels.size(), static_cast<size_t>(kNumPartLabels));
  EXPECT_EQ(JointPart(kThumbMcp), kThumbProximal);
  EXPECT_EQ(JointPart(kThumbIp), kThumbDistal);
  EXPECT_EQ(JointPart(kIndexMcp), kIndexProximal);
  EXPECT_EQ(JointPart(kIndexPip), kIndexDistal);
  EXPECT_EQ(JointPart(kPinkyDip), kPinkyDistal);
}

}  // namespace
}  // namespace handloop::sim

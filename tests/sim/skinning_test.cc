#include "sim/skinning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/hand_rig.h"
#include "sim/input_error.h"
#include "tests/sim/test_hands.h"

namespace handloop::sim {
namespace {

std::vector<float> Skin(const HandRig& rig, const HandPose& pose) {
  std::vector<float> xyz(3 * rig.mesh.vertices.size());
  SkinVertices(rig, PoseSkeleton(rig, pose), xyz.data());
  return xyz;
}

Eigen::Vector3d Vertex(const std::vector<float>& xyz, size_t i) {
  return Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
}

// True if joint is `ancestor` or lies below it in the skeleton.
bool IsAtOrBelow(int joint, int ancestor) {
  for (int j = joint; j >= 0; j = JointParent(j)) {
    if (j == ancestor) return true;
  }
  return false;
}

TEST(Skinning, RestPoseReproducesTheBindMesh) {
  const HandRig rig = BuildRig(testing::MakeBoxHand(), Side::kRight);
  const std::vector<float> xyz = Skin(rig, HandPose());
  for (size_t i = 0; i < rig.mesh.vertices.size(); ++i) {
    // Exact up to float rounding of the composed rest transforms.
    EXPECT_LT((Vertex(xyz, i) - rig.mesh.vertices[i].cast<double>()).norm(), 1e-4) << i;
  }
  const PosedSkeleton skeleton = PoseSkeleton(rig, HandPose());
  for (int joint = 0; joint < kNumJoints; ++joint) {
    EXPECT_LT((skeleton.joint_positions[joint] - rig.mesh.joints[joint]).norm(), 1e-9);
  }
}

TEST(Skinning, RotatingAJointMovesOnlyItsVerticesAndDescendants) {
  const HandRig rig = BuildRig(testing::MakeBoxHand(), Side::kRight);
  const std::vector<float> rest = Skin(rig, HandPose());
  for (const int joint : {kIndexPip, kThumbCmc, kRingMcp}) {
    HandPose pose;
    pose.dofs[FlexionDof(joint)] = 0.6;
    const std::vector<float> bent = Skin(rig, pose);
    int moved = 0;
    for (size_t i = 0; i < rig.mesh.vertices.size(); ++i) {
      const double motion = (Vertex(bent, i) - Vertex(rest, i)).norm();
      const int owner = rig.mesh.skin[i].joints[0];
      if (IsAtOrBelow(owner, joint)) {
        moved += motion > 1.0;
      } else {
        EXPECT_LT(motion, 1e-4) << JointName(joint) << " moved vertex of " << JointName(owner);
      }
    }
    EXPECT_GT(moved, 0) << JointName(joint);
  }
}

TEST(Skinning, FingertipKeypointsFollowForwardKinematics) {
  const HandRig rig = BuildRig(testing::MakeBoxHand(), Side::kRight);
  HandPose pose = *FindNamedPose("fist");
  pose.dofs[0] = 30;
  pose.dofs[2] = 400;
  pose.dofs[4] = 0.4;
  const PosedSkeleton skeleton = PoseSkeleton(rig, pose);
  const auto keypoints = Keypoints(skeleton);
  const std::vector<float> xyz = Skin(rig, pose);
  // Each vertex rigidly weighted to a distal bone keeps its distance to the fingertip.
  for (size_t i = 0; i < rig.mesh.vertices.size(); ++i) {
    const int owner = rig.mesh.skin[i].joints[0];
    if (!IsTipJoint(owner + 1) || JointFinger(owner) < 0) continue;
    const int tip = owner + 1;
    const double rest = (rig.mesh.vertices[i].cast<double>() - rig.mesh.joints[tip]).norm();
    EXPECT_NEAR((Vertex(xyz, i) - keypoints[tip - 1]).norm(), rest, 1e-3);
  }
  // Bone lengths are preserved by FK.
  for (int joint = 1; joint < kNumJoints; ++joint) {
    const int parent = JointParent(joint);
    EXPECT_NEAR((skeleton.joint_positions[joint] - skeleton.joint_positions[parent]).norm(),
                (rig.mesh.joints[joint] - rig.mesh.joints[parent]).norm(), 1e-9);
  }
  EXPECT_NEAR(keypoints[0].x(), 30.0, 1e-9);  // wrist is the translated origin
  EXPECT_NEAR(keypoints[0].z(), 400.0, 1e-9);
}

TEST(Skinning, TheRigDoesNotDependOnTheFrameTheMeshCameIn) {
  for (const Side side : {Side::kRight, Side::kLeft}) {
    HandMesh mesh = testing::MakeBoxHand();
    if (side == Side::kLeft) {
      for (auto& v : mesh.vertices) v.x() = -v.x();
      for (auto& j : mesh.joints) j.x() = -j.x();
    }
    Eigen::Isometry3d input_from_hand = Eigen::Isometry3d::Identity();
    input_from_hand.linear() = EulerXyzToMatrix(0.7, -1.9, 2.6);
    input_from_hand.translation() = Eigen::Vector3d(120, -40, 900);
    HandMesh moved = mesh;
    for (auto& v : moved.vertices) v = (input_from_hand * v.cast<double>()).cast<float>();
    for (auto& j : moved.joints) j = input_from_hand * j;
    const HandRig reference = BuildRig(mesh, side);
    const HandRig rig = BuildRig(moved, side);
    EXPECT_TRUE(
        (rig.hand_from_input * input_from_hand).isApprox(Eigen::Isometry3d::Identity(), 1e-9));
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
      ASSERT_LT((rig.mesh.vertices[i] - reference.mesh.vertices[i]).norm(), 1e-3) << i;
    }
    for (int joint = 0; joint < kNumJoints; ++joint) {
      EXPECT_LT((rig.flexion_axis[joint] - reference.flexion_axis[joint]).norm(), 1e-9);
      EXPECT_LT((rig.abduction_axis[joint] - reference.abduction_axis[joint]).norm(), 1e-9);
    }
    const HandPose fist = *FindNamedPose("fist");
    EXPECT_LT((PoseSkeleton(rig, fist).joint_positions[kRingTip] -
               PoseSkeleton(reference, fist).joint_positions[kRingTip])
                  .norm(),
              1e-6);
  }
}

TEST(Skinning, DegenerateRigsAreRefused) {
  HandMesh mesh = testing::MakeBoxHand();
  mesh.joints[kIndexPip] = mesh.joints[kIndexMcp];  // a bone of zero length
  EXPECT_THROW(BuildRig(mesh, Side::kRight), InputError);
  mesh = testing::MakeBoxHand();
  mesh.joints[kIndexDip] =
      mesh.joints[kIndexPip] + Eigen::Vector3d(0, 0, -20);  // along the flexion
  EXPECT_THROW(BuildRig(mesh, Side::kRight), InputError);
  mesh = testing::MakeBoxHand();
  mesh.joints[kRingTip].x() = std::nan("");
  EXPECT_THROW(BuildRig(mesh, Side::kRight), InputError);
}

TEST(Skinning, SignConventionsHoldForBothSides) {
  for (const Side side : {Side::kRight, Side::kLeft}) {
    HandMesh mesh = testing::MakeBoxHand();
    const double mirror = side == Side::kRight ? 1.0 : -1.0;
    if (side == Side::kLeft) {
      for (auto& v : mesh.vertices) v.x() = -v.x();
      for (auto& j : mesh.joints) j.x() = -j.x();
    }
    const HandRig rig = BuildRig(mesh, side);
    EXPECT_TRUE(rig.hand_from_input.isApprox(Eigen::Isometry3d::Identity(), 1e-9));
    const Eigen::Vector3d rest_tip = rig.mesh.joints[kIndexTip];
    HandPose curl;
    curl.dofs[FlexionDof(kIndexMcp)] = 0.5;
    // Flexion curls toward the palm, which faces -z.
    EXPECT_LT(PoseSkeleton(rig, curl).joint_positions[kIndexTip].z(), rest_tip.z() - 10);
    HandPose spread;
    spread.dofs[AbductionDof(kIndexMcp)] = 0.3;
    // Abduction turns toward the thumb: +x for a right hand, -x for a left one.
    EXPECT_GT(mirror * (PoseSkeleton(rig, spread).joint_positions[kIndexTip].x() - rest_tip.x()),
              5);
    HandPose thumb;
    thumb.dofs[FlexionDof(kThumbCmc)] = 0.5;
    EXPECT_LT(mirror * (PoseSkeleton(rig, thumb).joint_positions[kThumbTip].x() -
                        rig.mesh.joints[kThumbTip].x()),
              -5);
  }
}

}  // namespace
}  // namespace handloop::sim

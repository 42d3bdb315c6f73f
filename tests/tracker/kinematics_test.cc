#include "tracker/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "sim/hand_pose.h"
#include "sim/hand_rig.h"
#include "sim/hand_skeleton.h"
#include "sim/mesh_generator.h"
#include "sim/random.h"
#include "sim/skinning.h"
#include "tests/sim/test_hands.h"
#include "tests/sim/test_helpers.h"
#include "tracker/hand_model.h"

namespace handloop::tracker {
namespace {

using sim::testing::kDeg;

const HandModel& RightModel() {
  static const HandModel model = DefaultHandModel(Side::kRight);
  return model;
}

const HandModel& LeftModel() {
  static const HandModel model = DefaultHandModel(Side::kLeft);
  return model;
}

// Uniform in [lower, upper) as a pure function of (sample, dof) (splitmix64's
// finalizer), so the poses are the same on every platform.
double Uniform(std::uint32_t sample, int dof, double lower, double upper) {
  std::uint64_t bits =
      (std::uint64_t{sample} << 32 | static_cast<std::uint32_t>(dof)) + 0x9E3779B97F4A7C15ull;
  bits = (bits ^ (bits >> 30)) * 0xBF58476D1CE4E5B9ull;
  bits = (bits ^ (bits >> 27)) * 0x94D049BB133111EBull;
  bits ^= bits >> 31;
  return lower + (upper - lower) * sim::UniformFromBits(static_cast<std::uint32_t>(bits >> 32));
}

// A pose with joint angles anywhere within their limits and the hand anywhere in
// front of the camera, at any orientation.
Pose RandomPose(std::uint32_t index) {
  Pose pose;
  pose[kGlobalTx] = Uniform(index, kGlobalTx, -150.0, 150.0);
  pose[kGlobalTy] = Uniform(index, kGlobalTy, -150.0, 150.0);
  pose[kGlobalTz] = Uniform(index, kGlobalTz, 200.0, 600.0);
  for (int dof = kGlobalRx; dof <= kGlobalRz; ++dof) pose[dof] = Uniform(index, dof, -M_PI, M_PI);
  for (int dof = kThumbCmcFlex; dof < kNumDofs; ++dof) {
    pose[dof] = Uniform(index, dof, GetDofInfo(dof).lower, GetDofInfo(dof).upper);
  }
  return pose;
}

sim::HandPose ToSimPose(const Pose& pose) {
  sim::HandPose sim_pose;
  for (int dof = 0; dof < kNumDofs; ++dof) sim_pose.dofs[dof] = pose[dof];
  return sim_pose;
}

Pose FromSimPose(const sim::HandPose& sim_pose) {
  Pose pose;
  for (int dof = 0; dof < kNumDofs; ++dof) pose[dof] = sim_pose.dofs[dof];
  return pose;
}

Eigen::Matrix3d EulerMatrix(double rx, double ry, double rz) {
  return (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Hand-frame position of a joint for a pose that changes only joint angles.
Eigen::Vector3d HandFramePosition(const Skeleton& skeleton, const Pose& angles, int joint) {
  return ForwardKinematics(skeleton, angles).joint_frames[joint].translation();
}

constexpr int kIndexTip = 9;
constexpr int kThumbTip = 5;

TEST(Kinematics, JointTablesMatchTheSimulator) {
  for (int joint = 0; joint < kNumJoints; ++joint) {
    EXPECT_EQ(JointParent(joint), sim::JointParent(joint)) << joint;
    EXPECT_EQ(JointFinger(joint), sim::JointFinger(joint)) << joint;
    EXPECT_EQ(JointChainIndex(joint), sim::JointChainIndex(joint)) << joint;
    EXPECT_EQ(FlexionDof(joint), sim::FlexionDof(joint)) << joint;
    EXPECT_EQ(AbductionDof(joint), sim::AbductionDof(joint)) << joint;
  }
  for (int dof = 0; dof < kNumDofs; ++dof) EXPECT_EQ(DofJoint(dof), sim::GetDofInfo(dof).joint);
  EXPECT_THROW(JointParent(kNumJoints), std::out_of_range);
  EXPECT_THROW(DofJoint(-1), std::out_of_range);
}

TEST(Kinematics, DofTableMatchesTheSimulatorAndIsAnatomical) {
  std::set<std::string_view> names;
  for (int dof = 0; dof < kNumDofs; ++dof) {
    const DofInfo& info = GetDofInfo(dof);
    const sim::DofInfo& sim_info = sim::GetDofInfo(dof);
    names.insert(info.name);
    EXPECT_EQ(info.name, sim_info.name);
    EXPECT_EQ(info.lower, sim_info.lower) << info.name;
    EXPECT_EQ(info.upper, sim_info.upper) << info.name;
    EXPECT_EQ(IsTranslation(dof), dof <= kGlobalTz);
    if (dof <= kGlobalRz) {
      EXPECT_TRUE(std::isinf(info.lower) && std::isinf(info.upper)) << info.name;
      EXPECT_EQ(DofJoint(dof), -1);
      continue;
    }
    // Every joint angle can bend both ways from the straight rest pose, by less than
    // a half turn.
    EXPECT_LT(info.lower, 0.0) << info.name;
    EXPECT_GT(info.upper, 0.0) << info.name;
    EXPECT_LT(info.upper - info.lower, M_PI) << info.name;
    const int joint = DofJoint(dof);
    EXPECT_TRUE(FlexionDof(joint) == dof || AbductionDof(joint) == dof) << info.name;
  }
  EXPECT_EQ(names.size(), static_cast<size_t>(kNumDofs));
  EXPECT_THROW(GetDofInfo(kNumDofs), std::out_of_range);
}

TEST(Kinematics, RestPoseGivesTheRestJointsWithIdentityFrames) {
  for (const HandModel* model : {&RightModel(), &LeftModel()}) {
    const PosedSkeleton posed = ForwardKinematics(model->skeleton, Pose::Zero());
    for (int joint = 0; joint < kNumJoints; ++joint) {
      EXPECT_LT(
          (posed.joint_frames[joint].translation() - model->skeleton.rest_positions[joint]).norm(),
          1e-12)
          << joint;
      EXPECT_TRUE(posed.joint_frames[joint].linear().isIdentity(1e-15)) << joint;
    }
    const auto keypoints = posed.Keypoints();
    for (int k = 0; k < kNumKeypoints; ++k) {
      EXPECT_EQ(keypoints[k], model->skeleton.rest_positions[k + 1]);
    }
  }
}

TEST(Kinematics, TranslationMovesEveryJointAlike) {
  const Skeleton& skeleton = RightModel().skeleton;
  Pose pose = RandomPose(7);
  pose.head<3>().setZero();
  const PosedSkeleton at_origin = ForwardKinematics(skeleton, pose);
  const Eigen::Vector3d shift(12.5, -40.0, 350.0);
  pose.head<3>() = shift;
  const PosedSkeleton moved = ForwardKinematics(skeleton, pose);
  for (int joint = 0; joint < kNumJoints; ++joint) {
    EXPECT_LT((moved.joint_frames[joint].translation() -
               (at_origin.joint_frames[joint].translation() + shift))
                  .norm(),
              1e-9)
        << joint;
    EXPECT_TRUE(
        moved.joint_frames[joint].linear().isApprox(at_origin.joint_frames[joint].linear(), 1e-15));
  }
}

TEST(Kinematics, GlobalRotationIsRzRyRxAboutTheWrist) {
  const Skeleton& skeleton = RightModel().skeleton;
  Pose pose = Pose::Zero();
  pose.head<6>() << 5.0, -7.0, 400.0, 0.3, -0.8, 2.1;
  const Eigen::Matrix3d rotation = EulerMatrix(0.3, -0.8, 2.1);
  const PosedSkeleton posed = ForwardKinematics(skeleton, pose);
  for (int joint = 0; joint < kNumJoints; ++joint) {
    const Eigen::Vector3d expected = pose.head<3>() + rotation * skeleton.rest_positions[joint];
    EXPECT_LT((posed.joint_frames[joint].translation() - expected).norm(), 1e-9) << joint;
    EXPECT_TRUE(posed.joint_frames[joint].linear().isApprox(rotation, 1e-12));
  }
}

TEST(Kinematics, DofMovesJointMeansTheDofsJointOrAnAncestor) {
  for (int joint = 0; joint < kNumJoints; ++joint) {
    for (int dof = 0; dof < kNumDofs; ++dof) {
      bool expected = dof <= kGlobalRz;
      for (int j = joint; j >= 0; j = JointParent(j)) expected |= DofJoint(dof) == j;
      EXPECT_EQ(DofMovesJoint(dof, joint), expected) << dof << " " << joint;
    }
  }
  EXPECT_TRUE(DofMovesJoint(kIndexMcpFlex, kIndexTip));
  EXPECT_TRUE(DofMovesJoint(kIndexMcpAbd, 6));
  EXPECT_FALSE(DofMovesJoint(kIndexMcpFlex, kWristJoint));
  EXPECT_FALSE(DofMovesJoint(kIndexPipFlex, 6));
  EXPECT_FALSE(DofMovesJoint(kMiddleMcpFlex, kIndexTip));
  EXPECT_TRUE(DofMovesJoint(kGlobalRx, kForearmJoint));
  EXPECT_THROW(DofMovesJoint(kNumDofs, 0), std::out_of_range);
}

// PointJacobian against central differences of ForwardKinematics, for a point fixed in
// each joint's frame, at random poses within the limits. The relative error is taken
// against the column's norm, or absolutely for columns under 1 mm per unit.
TEST(Kinematics, PointJacobianMatchesCentralDifferences) {
  for (const HandModel* model : {&RightModel(), &LeftModel()}) {
    double worst = 0.0;
    for (std::uint32_t sample = 0; sample < 100; ++sample) {
      const Pose pose = RandomPose(sample);
      const PosedSkeleton posed = ForwardKinematics(model->skeleton, pose);
      for (int dof = 0; dof < kNumDofs; ++dof) {
        EXPECT_NEAR(posed.dof_axis[dof].norm(), 1.0, 1e-12) << dof;
      }
      for (int joint = 0; joint < kNumJoints; ++joint) {
        const Eigen::Vector3d local(3.0 + joint, -4.0, 2.5);  // off the joint, off its axes
        const Eigen::Vector3d point = posed.joint_frames[joint] * local;
        const auto jacobian = PointJacobian(posed, joint, point);
        for (int dof = 0; dof < kNumDofs; ++dof) {
          const double step = IsTranslation(dof) ? 1e-3 : 1e-5;
          Pose plus = pose, minus = pose;
          plus[dof] += step;
          minus[dof] -= step;
          const Eigen::Vector3d difference =
              (ForwardKinematics(model->skeleton, plus).joint_frames[joint] * local -
               ForwardKinematics(model->skeleton, minus).joint_frames[joint] * local) /
              (2.0 * step);
          if (!DofMovesJoint(dof, joint)) {
            // The DOF does not enter this joint's chain at all.
            EXPECT_EQ(difference, Eigen::Vector3d::Zero()) << dof << " " << joint;
            EXPECT_EQ(jacobian.col(dof), Eigen::Vector3d::Zero()) << dof << " " << joint;
            continue;
          }
          const double error =
              (jacobian.col(dof) - difference).norm() / std::max(difference.norm(), 1.0);
          worst = std::max(worst, error);
          EXPECT_LT(error, 1e-6) << "sample " << sample << " dof " << GetDofInfo(dof).name
                                 << " joint " << joint;
        }
      }
    }
    RecordProperty(model->skeleton.side == Side::kRight ? "worst_right" : "worst_left",
                   ::testing::PrintToString(worst));
  }
}

TEST(Kinematics, PositiveFlexionCurlsTowardThePalm) {
  for (const HandModel* model : {&RightModel(), &LeftModel()}) {
    const Skeleton& skeleton = model->skeleton;
    for (int dof = kThumbCmcFlex; dof < kNumDofs; ++dof) {
      if (FlexionDof(DofJoint(dof)) != dof || dof == kThumbCmcFlex) continue;
      const int tip = kFirstFingerJoint + kJointsPerFinger * JointFinger(DofJoint(dof)) + 3;
      const double rest_z = skeleton.rest_positions[tip].z();
      Pose pose = Pose::Zero();
      pose[dof] = 30 * kDeg;
      EXPECT_LT(HandFramePosition(skeleton, pose, tip).z(), rest_z - 3.0) << GetDofInfo(dof).name;
      pose[dof] = -10 * kDeg;
      EXPECT_GT(HandFramePosition(skeleton, pose, tip).z(), rest_z + 1.0) << GetDofInfo(dof).name;
    }
  }
}

TEST(Kinematics, PositiveAbductionTurnsTowardTheThumbSide) {
  for (const HandModel* model : {&RightModel(), &LeftModel()}) {
    const Skeleton& skeleton = model->skeleton;
    const double thumb_side = skeleton.side == Side::kRight ? 1.0 : -1.0;
    for (const int dof : {kIndexMcpAbd, kMiddleMcpAbd, kRingMcpAbd, kPinkyMcpAbd}) {
      const int tip = DofJoint(dof) + 3;
      Pose pose = Pose::Zero();
      pose[dof] = 15 * kDeg;
      const Eigen::Vector3d moved = HandFramePosition(skeleton, pose, tip);
      EXPECT_GT(thumb_side * (moved.x() - skeleton.rest_positions[tip].x()), 10.0)
          << GetDofInfo(dof).name;
      // Abduction stays in the palm plane.
      EXPECT_NEAR(moved.z(), skeleton.rest_positions[tip].z(), 1e-9);
    }
  }
}

TEST(Kinematics, ThumbCmcFlexesAcrossThePalmAndAbductsInFrontOfIt) {
  for (const HandModel* model : {&RightModel(), &LeftModel()}) {
    const Skeleton& skeleton = model->skeleton;
    const double thumb_side = skeleton.side == Side::kRight ? 1.0 : -1.0;
    const Eigen::Vector3d rest_tip = skeleton.rest_positions[kThumbTip];
    Pose pose = Pose::Zero();
    pose[kThumbCmcFlex] = 20 * kDeg;
    EXPECT_LT(thumb_side * (HandFramePosition(skeleton, pose, kThumbTip).x() - rest_tip.x()),
              -10.0);
    pose = Pose::Zero();
    pose[kThumbCmcAbd] = 20 * kDeg;
    EXPECT_LT(HandFramePosition(skeleton, pose, kThumbTip).z(), rest_tip.z() - 10.0);
  }
}

// The same pose must put the keypoints where the simulator puts them for its default
// hand. The tracker's rest joints are the simulator's rounded to 0.1 mm (at most
// 0.09 mm off, so bone directions and axes within about 0.1 mm / 17 mm = 0.006 rad
// on the shortest bones); through chains of up to three rotations about such axes,
// with levers under 100 mm, that stays under 1 mm (measured: 0.22 mm). A sign or
// axis-order mistake moves fingertips by centimetres.
TEST(Kinematics, KeypointsMatchTheSimulatorForTheSamePose) {
  for (const sim::Side side : {sim::Side::kRight, sim::Side::kLeft}) {
    const sim::HandRig& rig = sim::testing::DefaultRig(side);
    const Skeleton& skeleton =
        side == sim::Side::kRight ? RightModel().skeleton : LeftModel().skeleton;
    std::vector<Pose> poses;
    for (const std::string& name : sim::NamedPoseNames()) {
      poses.push_back(FromSimPose(*sim::FindNamedPose(name)));
    }
    for (std::uint32_t sample = 0; sample < 50; ++sample) poses.push_back(RandomPose(sample));
    double worst = 0.0;
    for (const Pose& pose : poses) {
      const auto expected = sim::Keypoints(sim::PoseSkeleton(rig, ToSimPose(pose)));
      const auto keypoints = ForwardKinematics(skeleton, pose).Keypoints();
      for (int k = 0; k < kNumKeypoints; ++k) {
        worst = std::max(worst, (keypoints[k] - expected[k]).norm());
      }
    }
    EXPECT_LT(worst, 1.0);
    RecordProperty(side == sim::Side::kRight ? "worst_right_mm" : "worst_left_mm",
                   ::testing::PrintToString(worst));
  }
}

// Mirroring the right hand in x gives the left hand with the mirrored pose: the
// translation's x and the rotations about y and z change sign (M Rz(a) M = Rz(-a),
// M Ry(b) M = Ry(-b), M Rx(c) M = Rx(c) for M = diag(-1, 1, 1)), joint angles stay.
TEST(Kinematics, LeftHandIsTheMirrorOfTheRight) {
  const Eigen::Vector3d mirror(-1.0, 1.0, 1.0);
  for (int joint = 0; joint < kNumJoints; ++joint) {
    EXPECT_EQ(LeftModel().skeleton.rest_positions[joint],
              RightModel().skeleton.rest_positions[joint].cwiseProduct(mirror));
    // Rotation axes are pseudo-vectors: they mirror as -M a.
    EXPECT_LT((LeftModel().skeleton.flexion_axis[joint] +
               RightModel().skeleton.flexion_axis[joint].cwiseProduct(mirror))
                  .norm(),
              1e-12);
    EXPECT_LT((LeftModel().skeleton.abduction_axis[joint] +
               RightModel().skeleton.abduction_axis[joint].cwiseProduct(mirror))
                  .norm(),
              1e-12);
  }
  for (std::uint32_t sample = 0; sample < 20; ++sample) {
    const Pose right_pose = RandomPose(sample);
    Pose left_pose = right_pose;
    left_pose[kGlobalTx] = -right_pose[kGlobalTx];
    left_pose[kGlobalRy] = -right_pose[kGlobalRy];
    left_pose[kGlobalRz] = -right_pose[kGlobalRz];
    const auto right = ForwardKinematics(RightModel().skeleton, right_pose).Keypoints();
    const auto left = ForwardKinematics(LeftModel().skeleton, left_pose).Keypoints();
    for (int k = 0; k < kNumKeypoints; ++k) {
      EXPECT_LT((left[k] - right[k].cwiseProduct(mirror)).norm(), 1e-9) << sample << " " << k;
    }
  }
}

TEST(Kinematics, MakeSkeletonRefusesDegenerateBones) {
  auto rest = RightModel().skeleton.rest_positions;
  rest[7] = rest[6];  // index PIP on its MCP
  EXPECT_THROW(MakeSkeleton(Side::kRight, rest), std::invalid_argument);
  rest = RightModel().skeleton.rest_positions;
  rest[7] = rest[6] + Eigen::Vector3d(0.0, 0.0, -20.0);  // a phalanx pointing into the palm
  EXPECT_THROW(MakeSkeleton(Side::kRight, rest), std::invalid_argument);
  rest = RightModel().skeleton.rest_positions;
  rest[3].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(MakeSkeleton(Side::kRight, rest), std::invalid_argument);
}

}  // namespace
}  // namespace handloop::tracker

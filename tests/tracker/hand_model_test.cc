#include "tracker/hand_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <vector>

#include "sim/hand_rig.h"
#include "sim/mesh_generator.h"
#include "sim/skinning.h"
#include "tests/sim/test_hands.h"

namespace handloop::tracker {
namespace {

// Signed distance from a point to the union of the model's 1-sigma spheres (exact
// outside the union, a lower bound on the depth inside), and the nearest sphere.
struct UnionDistance {
  double distance = std::numeric_limits<double>::infinity();
  int nearest = -1;
};

UnionDistance DistanceToSpheres(const std::vector<PosedGaussian>& spheres,
                                const Eigen::Vector3d& point) {
  UnionDistance result;
  for (size_t i = 0; i < spheres.size(); ++i) {
    const double distance = (point - spheres[i].center).norm() - spheres[i].sigma;
    if (distance < result.distance) result = {distance, static_cast<int>(i)};
  }
  return result;
}

// Inside/outside of a closed mesh on a regular grid, by the parity of crossings of a
// line along z through each grid column.
class MeshInterior {
 public:
  MeshInterior(const sim::HandMesh& mesh, const Eigen::AlignedBox3d& box, double spacing)
      : box_(box), spacing_(spacing) {
    columns_ = ((box.max() - box.min()).head<2>() / spacing).array().ceil().cast<int>();
    crossings_.resize(static_cast<size_t>(columns_.prod()));
    for (const Eigen::Vector3i& triangle : mesh.triangles) {
      const Eigen::Vector3d a = mesh.vertices[triangle[0]].cast<double>();
      const Eigen::Vector3d b = mesh.vertices[triangle[1]].cast<double>();
      const Eigen::Vector3d c = mesh.vertices[triangle[2]].cast<double>();
      const Eigen::Vector2d low = a.head<2>().cwiseMin(b.head<2>()).cwiseMin(c.head<2>());
      const Eigen::Vector2d high = a.head<2>().cwiseMax(b.head<2>()).cwiseMax(c.head<2>());
      const Eigen::Array2i first = ColumnOf(low).max(0);
      const Eigen::Array2i last = (ColumnOf(high) + 1).min(columns_ - 1);
      const double area = Cross2((b - a).head<2>(), (c - a).head<2>());
      if (std::abs(area) < 1e-12) continue;  // seen edge-on: no line crosses it
      for (int j = first.y(); j <= last.y(); ++j) {
        for (int i = first.x(); i <= last.x(); ++i) {
          const Eigen::Vector2d p = ColumnCentre(i, j);
          // Barycentric coordinates in the xy projection.
          const double u = Cross2(p - a.head<2>(), (c - a).head<2>()) / area;
          const double v = Cross2((b - a).head<2>(), p - a.head<2>()) / area;
          if (u < 0.0 || v < 0.0 || u + v > 1.0) continue;
          crossings_[Column(i, j)].push_back(a.z() + u * (b.z() - a.z()) + v * (c.z() - a.z()));
        }
      }
    }
    for (auto& column : crossings_) std::sort(column.begin(), column.end());
  }

  int columns_x() const { return columns_.x(); }
  int columns_y() const { return columns_.y(); }
  // Off-round positions, so that no line runs exactly through a mesh vertex.
  Eigen::Vector2d ColumnCentre(int i, int j) const {
    return box_.min().head<2>() + spacing_ * Eigen::Vector2d(i + 0.371, j + 0.413);
  }
  // Whether (column, z) is inside; false for columns with an odd crossing count.
  bool Inside(int i, int j, double z) const {
    const auto& column = crossings_[Column(i, j)];
    if (column.size() % 2) return false;
    const auto above = std::upper_bound(column.begin(), column.end(), z) - column.begin();
    return above % 2 == 1;
  }

 private:
  static double Cross2(const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    return p.x() * q.y() - p.y() * q.x();
  }
  Eigen::Array2i ColumnOf(const Eigen::Vector2d& p) const {
    return ((p - box_.min().head<2>()) / spacing_).array().floor().cast<int>();
  }
  size_t Column(int i, int j) const { return static_cast<size_t>(i + columns_.x() * j); }

  Eigen::AlignedBox3d box_;
  double spacing_;
  Eigen::Array2i columns_;
  std::vector<std::vector<double>> crossings_;
};

struct SurfaceFit {
  double mean_abs_distance = 0.0;  // mesh vertices to the spheres' union surface, mm
  double mean_signed_distance = 0.0;
  double covered = 0.0;    // fraction of the mesh's volume inside the union
  double overshoot = 0.0;  // fraction of the union's volume outside the mesh
  std::map<int, double> mean_abs_distance_by_label;
};

SurfaceFit FitToMesh(const HandModel& model, const sim::HandRig& rig) {
  const std::vector<PosedGaussian> spheres =
      PoseGaussians(model, ForwardKinematics(model.skeleton, Pose::Zero()));
  SurfaceFit fit;
  std::map<int, int> count_by_label;
  for (size_t v = 0; v < rig.mesh.vertices.size(); ++v) {
    const double distance =
        DistanceToSpheres(spheres, rig.mesh.vertices[v].cast<double>()).distance;
    fit.mean_abs_distance += std::abs(distance);
    fit.mean_signed_distance += distance;
    fit.mean_abs_distance_by_label[rig.labels[v]] += std::abs(distance);
    ++count_by_label[rig.labels[v]];
  }
  fit.mean_abs_distance /= rig.mesh.vertices.size();
  fit.mean_signed_distance /= rig.mesh.vertices.size();
  for (auto& [label, sum] : fit.mean_abs_distance_by_label) sum /= count_by_label[label];

  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3f& vertex : rig.mesh.vertices) box.extend(vertex.cast<double>());
  for (const PosedGaussian& sphere : spheres) {
    box.extend((sphere.center.array() - sphere.sigma).matrix());
    box.extend((sphere.center.array() + sphere.sigma).matrix());
  }
  constexpr double kSpacing = 1.5;
  const MeshInterior interior(rig.mesh, box, kSpacing);
  long mesh_volume = 0, union_volume = 0, both = 0;
  for (int j = 0; j < interior.columns_y(); ++j) {
    for (int i = 0; i < interior.columns_x(); ++i) {
      const Eigen::Vector2d xy = interior.ColumnCentre(i, j);
      for (double z = box.min().z() + 0.29 * kSpacing; z < box.max().z(); z += kSpacing) {
        const bool in_mesh = interior.Inside(i, j, z);
        const bool in_union = DistanceToSpheres(spheres, {xy.x(), xy.y(), z}).distance < 0.0;
        mesh_volume += in_mesh;
        union_volume += in_union;
        both += in_mesh && in_union;
      }
    }
  }
  fit.covered = static_cast<double>(both) / mesh_volume;
  fit.overshoot = static_cast<double>(union_volume - both) / union_volume;
  return fit;
}

TEST(HandModel, DefaultSkeletonIsTheSimulatorsDefaultHand) {
  for (const sim::Side side : {sim::Side::kRight, sim::Side::kLeft}) {
    const sim::HandRig& rig = sim::testing::DefaultRig(side);
    const Skeleton skeleton =
        DefaultHandModel(side == sim::Side::kRight ? Side::kRight : Side::kLeft).skeleton;
    double worst_joint = 0.0, worst_axis = 0.0;
    for (int joint = 0; joint < kNumJoints; ++joint) {
      worst_joint =
          std::max(worst_joint, (skeleton.rest_positions[joint] - rig.mesh.joints[joint]).norm());
      worst_axis =
          std::max({worst_axis, (skeleton.flexion_axis[joint] - rig.flexion_axis[joint]).norm(),
                    (skeleton.abduction_axis[joint] - rig.abduction_axis[joint]).norm()});
    }
    // Rounded to 0.1 mm: at most sqrt(3) * 0.05 mm off.
    EXPECT_LT(worst_joint, 0.087);
    EXPECT_LT(worst_axis, 0.01);
    RecordProperty(side == sim::Side::kRight ? "right_joint_mm" : "left_joint_mm",
                   ::testing::PrintToString(worst_joint));
    RecordProperty(side == sim::Side::kRight ? "right_axis" : "left_axis",
                   ::testing::PrintToString(worst_axis));
  }
  const Skeleton& skeleton = DefaultHandModel().skeleton;
  EXPECT_NEAR((skeleton.rest_positions[13] - skeleton.rest_positions[kWristJoint]).norm(), 185.0,
              0.1);
}

TEST(HandModel, DefaultModelHasGaussiansOnEveryPartAndBone) {
  const HandModel model = DefaultHandModel();
  EXPECT_GE(model.gaussians.size(), 30u);
  EXPECT_LE(model.gaussians.size(), 40u);
  std::map<int, int> per_label, per_joint;
  for (const ModelGaussian& gaussian : model.gaussians) {
    ++per_label[gaussian.label];
    ++per_joint[gaussian.joint];
    EXPECT_GT(gaussian.sigma, 5.0);
    EXPECT_LT(gaussian.sigma, 25.0);
    // The part of the bone it rides on (the simulator's JointPart).
    EXPECT_EQ(gaussian.label, sim::JointPart(gaussian.joint)) << gaussian.joint;
  }
  for (int label = 1; label <= 12; ++label) EXPECT_GT(per_label[label], 0) << label;
  for (int joint = 0; joint < kNumJoints; ++joint) {
    if (JointChainIndex(joint) == 3) continue;  // tips carry no bone
    EXPECT_GT(per_joint[joint], 0) << joint;
  }
}

// The union of the 1-sigma spheres against the simulator's default mesh: the mesh's
// vertices lie close to the union's surface on average, and the union fills most of
// the mesh without bulging far out of it. Spheres cannot follow the flat palm and the
// cylindrical phalanges exactly, hence the tolerances.
TEST(HandModel, OneSigmaSpheresApproximateTheDefaultMeshSurface) {
  for (const sim::Side side : {sim::Side::kRight, sim::Side::kLeft}) {
    const SurfaceFit fit =
        FitToMesh(DefaultHandModel(side == sim::Side::kRight ? Side::kRight : Side::kLeft),
                  sim::testing::DefaultRig(side));
    EXPECT_LT(fit.mean_abs_distance, 1.5);
    EXPECT_LT(std::abs(fit.mean_signed_distance), 1.0);
    EXPECT_GT(fit.covered, 0.85);
    EXPECT_LT(fit.overshoot, 0.12);
    for (const auto& [label, distance] : fit.mean_abs_distance_by_label) {
      EXPECT_LT(distance, 2.5) << "label " << label;
    }
    const char* prefix = side == sim::Side::kRight ? "right_" : "left_";
    RecordProperty(std::string(prefix) + "mean_abs_mm",
                   ::testing::PrintToString(fit.mean_abs_distance));
    RecordProperty(std::string(prefix) + "mean_signed_mm",
                   ::testing::PrintToString(fit.mean_signed_distance));
    RecordProperty(std::string(prefix) + "covered", ::testing::PrintToString(fit.covered));
    RecordProperty(std::string(prefix) + "overshoot", ::testing::PrintToString(fit.overshoot));
    for (const auto& [label, distance] : fit.mean_abs_distance_by_label) {
      RecordProperty(std::string(prefix) + "label_" + std::to_string(label) + "_mm",
                     ::testing::PrintToString(distance));
    }
  }
}

// Each Gaussian stands for the mesh vertices whose nearest sphere it is; most of them
// carry its part label.
TEST(HandModel, GaussianLabelsAreThePartsOfTheMeshTheyCover) {
  for (const sim::Side side : {sim::Side::kRight, sim::Side::kLeft}) {
    const sim::HandRig& rig = sim::testing::DefaultRig(side);
    const HandModel model =
        DefaultHandModel(side == sim::Side::kRight ? Side::kRight : Side::kLeft);
    const std::vector<PosedGaussian> spheres =
        PoseGaussians(model, ForwardKinematics(model.skeleton, Pose::Zero()));
    std::vector<std::map<int, int>> labels_won(spheres.size());
    for (size_t v = 0; v < rig.mesh.vertices.size(); ++v) {
      const int nearest = DistanceToSpheres(spheres, rig.mesh.vertices[v].cast<double>()).nearest;
      ++labels_won[nearest][rig.labels[v]];
    }
    for (size_t i = 0; i < spheres.size(); ++i) {
      int total = 0, matching = labels_won[i][spheres[i].label];
      for (const auto& [label, count] : labels_won[i]) total += count;
      EXPECT_GT(total, 10) << "Gaussian " << i << " stands for almost no surface";
      EXPECT_GT(matching, total / 2) << "Gaussian " << i << " label " << int{spheres[i].label};
    }
  }
}

TEST(HandModel, LeftModelIsTheMirrorOfTheRight) {
  const HandModel right = DefaultHandModel(Side::kRight);
  const HandModel left = DefaultHandModel(Side::kLeft);
  EXPECT_EQ(left.skeleton.side, Side::kLeft);
  ASSERT_EQ(left.gaussians.size(), right.gaussians.size());
  const Eigen::Vector3d mirror(-1.0, 1.0, 1.0);
  for (size_t i = 0; i < right.gaussians.size(); ++i) {
    EXPECT_EQ(left.gaussians[i].joint, right.gaussians[i].joint);
    EXPECT_EQ(left.gaussians[i].label, right.gaussians[i].label);
    EXPECT_EQ(left.gaussians[i].sigma, right.gaussians[i].sigma);
    EXPECT_EQ(left.gaussians[i].offset, right.gaussians[i].offset.cwiseProduct(mirror));
  }
}

TEST(HandModel, PosedGaussiansRideRigidlyOnTheirJoints) {
  const HandModel model = DefaultHandModel();
  Pose pose = Pose::Zero();
  pose.head<6>() << 10.0, 20.0, 400.0, 0.4, -0.3, 1.2;
  pose[kIndexMcpFlex] = 0.7;
  pose[kThumbCmcAbd] = 0.5;
  const PosedSkeleton posed = ForwardKinematics(model.skeleton, pose);
  const std::vector<PosedGaussian> centres = PoseGaussians(model, posed);
  ASSERT_EQ(centres.size(), model.gaussians.size());
  std::vector<PosedGaussian> reused(3);
  PoseGaussians(model, posed, &reused);
  for (size_t i = 0; i < centres.size(); ++i) {
    const ModelGaussian& gaussian = model.gaussians[i];
    const Eigen::Isometry3d& frame = posed.joint_frames[gaussian.joint];
    // The offset is fixed in the joint's frame, so its distance to the joint is too.
    EXPECT_NEAR((centres[i].center - frame.translation()).norm(), gaussian.offset.norm(), 1e-9);
    EXPECT_LT((centres[i].center - frame * gaussian.offset).norm(), 1e-12);
    EXPECT_EQ(centres[i].sigma, gaussian.sigma);
    EXPECT_EQ(centres[i].joint, gaussian.joint);
    EXPECT_EQ(centres[i].label, gaussian.label);
    EXPECT_EQ(reused[i].center, centres[i].center);
  }
  EXPECT_EQ(reused.size(), centres.size());
  // At rest the centres are rest joint + offset in the hand frame.
  const auto rest = PoseGaussians(model, ForwardKinematics(model.skeleton, Pose::Zero()));
  for (size_t i = 0; i < rest.size(); ++i) {
    const ModelGaussian& gaussian = model.gaussians[i];
    EXPECT_LT(
        (rest[i].center - (model.skeleton.rest_positions[gaussian.joint] + gaussian.offset)).norm(),
        1e-12);
  }
}

TEST(HandModel, ScalingStretchesThePalmAndLengthensTheFingers) {
  const HandModel model = DefaultHandModel(Side::kLeft);
  const HandModel same = ScaledHandModel(model, 1.0, 1.0, 1.0);
  const HandModel scaled = ScaledHandModel(model, 1.1, 0.9, 1.2);
  EXPECT_EQ(scaled.skeleton.side, Side::kLeft);
  const Eigen::Vector3d palm_scale(0.9, 1.1, 0.9);
  const auto& rest = model.skeleton.rest_positions;
  const auto& scaled_rest = scaled.skeleton.rest_positions;
  for (int joint = 0; joint < kNumJoints; ++joint) {
    EXPECT_EQ(same.skeleton.rest_positions[joint], rest[joint]);
    EXPECT_LT((same.skeleton.flexion_axis[joint] - model.skeleton.flexion_axis[joint]).norm(),
              1e-15);
    if (JointChainIndex(joint) <= 0) {
      EXPECT_LT((scaled_rest[joint] - rest[joint].cwiseProduct(palm_scale)).norm(), 1e-12);
    } else {
      // A finger bone: same direction, 1.1 times as long, so its flexion axis is the same.
      const int parent = JointParent(joint);
      EXPECT_LT(
          (scaled_rest[joint] - scaled_rest[parent] - 1.1 * (rest[joint] - rest[parent])).norm(),
          1e-12);
      if (JointChainIndex(joint) >= 2) {
        EXPECT_LT(
            (scaled.skeleton.flexion_axis[parent] - model.skeleton.flexion_axis[parent]).norm(),
            1e-12);
      }
    }
  }
  for (size_t i = 0; i < model.gaussians.size(); ++i) {
    const ModelGaussian& gaussian = model.gaussians[i];
    const Eigen::Vector3d expected = gaussian.joint <= kWristJoint
                                         ? Eigen::Vector3d(gaussian.offset.cwiseProduct(palm_scale))
                                         : Eigen::Vector3d(1.1 * gaussian.offset);
    EXPECT_LT((scaled.gaussians[i].offset - expected).norm(), 1e-12);
    EXPECT_DOUBLE_EQ(scaled.gaussians[i].sigma, 1.2 * gaussian.sigma);
    EXPECT_EQ(scaled.gaussians[i].label, gaussian.label);
    EXPECT_EQ(scaled.gaussians[i].joint, gaussian.joint);
  }
  EXPECT_THROW(ScaledHandModel(model, 0.0, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(ScaledHandModel(model, 1.0, -1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(ScaledHandModel(model, 1.0, 1.0, std::nan("")), std::invalid_argument);
}

// A scaled default model approximates the simulator's hand of that size, whose
// generator scales lengths with length_mm and knuckle spacing and finger radii with
// palm_width_mm (its forearm stub has a length of its own, set to match here). The
// remaining joint error comes from details the three scales do not capture (the
// knuckle arc and finger lengths depend a little on the width). Coverage drops for a
// long, narrow hand: its palm rows move apart while their sigmas shrink.
TEST(HandModel, ScaledModelFitsTheSimulatorsHandOfThatSize) {
  for (const auto& [length, width] : {std::pair{205.0, 78.0}, std::pair{165.0, 92.0}}) {
    sim::HandShape shape;
    shape.length_mm = length;
    shape.palm_width_mm = width;
    const double length_scale = length / 185.0;
    const double width_scale = width / 85.0;
    shape.forearm_length_mm *= length_scale;
    const sim::HandRig rig =
        sim::BuildRig(sim::GenerateHandMesh(shape, sim::Side::kRight), sim::Side::kRight);
    const HandModel model =
        ScaledHandModel(DefaultHandModel(), length_scale, width_scale, width_scale);
    double worst_joint = 0.0;
    for (int joint = 0; joint < kNumJoints; ++joint) {
      worst_joint = std::max(
          worst_joint, (model.skeleton.rest_positions[joint] - rig.mesh.joints[joint]).norm());
    }
    const SurfaceFit fit = FitToMesh(model, rig);
    EXPECT_LT(worst_joint, 4.0) << length << " x " << width;
    EXPECT_LT(fit.mean_abs_distance, 2.0) << length << " x " << width;
    EXPECT_GT(fit.covered, 0.7) << length << " x " << width;
    EXPECT_LT(fit.overshoot, 0.15) << length << " x " << width;
    const std::string prefix = std::to_string(static_cast<int>(length)) + "_";
    RecordProperty(prefix + "worst_joint_mm", ::testing::PrintToString(worst_joint));
    RecordProperty(prefix + "mean_abs_mm", ::testing::PrintToString(fit.mean_abs_distance));
    RecordProperty(prefix + "covered", ::testing::PrintToString(fit.covered));
    RecordProperty(prefix + "overshoot", ::testing::PrintToString(fit.overshoot));
  }
}

}  // namespace
}  // namespace handloop::tracker

namespace handloop::tracker {
namespace {

// Diagnostic (disabled): for each Gaussian, the signed distance of the mesh vertices
// nearest to it (negative: the sphere reaches beyond the mesh there).
TEST(HandModel, DISABLED_PerGaussianFit) {
  const sim::HandRig& rig = sim::testing::DefaultRig(sim::Side::kRight);
  const HandModel model = DefaultHandModel();
  const std::vector<PosedGaussian> spheres =
      PoseGaussians(model, ForwardKinematics(model.skeleton, Pose::Zero()));
  std::vector<double> sum(spheres.size()), lo(spheres.size(), 1e9);
  std::vector<int> n(spheres.size());
  for (const Eigen::Vector3f& v : rig.mesh.vertices) {
    const UnionDistance d = DistanceToSpheres(spheres, v.cast<double>());
    sum[d.nearest] += d.distance;
    lo[d.nearest] = std::min(lo[d.nearest], d.distance);
    ++n[d.nearest];
  }
  for (size_t i = 0; i < spheres.size(); ++i) {
    std::printf("g%zu j%d s%.1f: n %d mean signed %.2f min %.2f\n", i, spheres[i].joint,
                spheres[i].sigma, n[i], sum[i] / std::max(1, n[i]), lo[i]);
  }
}
}  // namespace
}  // namespace handloop::tracker

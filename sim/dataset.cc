#include "sim/dataset.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "sim/hand_pose.h"
#include "sim/input_error.h"
#include "sim/internal/json_lines.h"
#include "sim/internal/yaml_fields.h"
#include "sim/random.h"
#include "sim/simulated_camera.h"

namespace handloop::sim {
namespace {

constexpr double kDegree = M_PI / 180.0;
// The palm's centre in the hand frame (fingers along -y from the wrist): where the
// sampled distance and image position apply.
const Eigen::Vector3d kPalmCentreInHand(0.0, -50.0, 0.0);

DatasetShape Shape(std::vector<std::pair<const char*, const char*>> keys) {
  DatasetShape shape;
  for (const auto& [key, value] : keys) {
    SetShapeKey(key, value, &shape.shape);
    shape.keys.push_back(std::string(key) + "=" + value);
  }
  if (shape.keys.empty()) shape.keys.push_back("default");
  return shape;
}

// Uniform and normal draws of one item: a pure function of (seed, item, draw number).
class ItemDraws {
 public:
  ItemDraws(std::uint64_t seed, std::uint64_t item) : seed_(seed), item_(item) {}
  double Uniform() { return UniformFromBits(NextWord()); }
  double Uniform(double low, double high) { return low + (high - low) * Uniform(); }
  double Normal() { return StandardNormalFromBits(NextWord()); }
  bool Chance(double probability) { return Uniform() < probability; }

 private:
  std::uint32_t NextWord() {
    if (used_ == 4) {
      // The item index fills the frame and sub-index words, so items beyond 2^32 differ.
      words_ = RandomBits(seed_, RandomStream::kDatasetItem, static_cast<std::uint32_t>(item_),
                          block_++, static_cast<std::uint32_t>(item_ >> 32));
      used_ = 0;
    }
    return words_[used_++];
  }
  std::uint64_t seed_, item_;
  std::uint32_t block_ = 0;
  std::array<std::uint32_t, 4> words_{};
  int used_ = 4;
};

double Lerp(double low, double high, double t) {
  return low + (high - low) * std::clamp(t, 0.0, 1.0);
}

void SetWithinLimits(int dof, double value, HandPose* pose) {
  const DofInfo& info = GetDofInfo(dof);
  pose->dofs[dof] = std::clamp(value, info.lower, info.upper);
}

// Joint angles: one grip shared by the hand, each finger near it and nearer still
// to its neighbour; PIP near its MCP, DIP two thirds of PIP (tendon coupling); the
// spread shared, reduced when the fingers are flexed (taut collateral ligaments).
void SampleArticulation(ItemDraws* draws, HandPose* pose) {
  const double grip = draws->Chance(0.25) ? 0.3 * draws->Uniform() : draws->Uniform();
  const double spread = draws->Uniform();
  static constexpr int kMcps[] = {kIndexMcp, kMiddleMcp, kRingMcp, kPinkyMcp};
  static constexpr double kSpreadDirection[] = {1.0, 0.2, -0.6, -1.0};  // toward the thumb
  double previous = grip;
  for (int finger = 0; finger < 4; ++finger) {
    const int mcp = kMcps[finger];
    const double own = std::clamp(grip + 0.35 * draws->Normal(), 0.0, 1.0);
    const double curl = finger == 0 ? own : 0.5 * own + 0.5 * previous;
    previous = curl;
    const int mcp_flex = FlexionDof(mcp), pip_flex = FlexionDof(mcp + 1);
    const int dip_flex = FlexionDof(mcp + 2), mcp_abduction = AbductionDof(mcp);
    const DofInfo& mcp_info = GetDofInfo(mcp_flex);
    const DofInfo& pip_info = GetDofInfo(pip_flex);
    SetWithinLimits(mcp_flex, Lerp(mcp_info.lower, mcp_info.upper, curl + 0.15 * draws->Normal()),
                    pose);
    SetWithinLimits(pip_flex, Lerp(pip_info.lower, pip_info.upper, curl + 0.2 * draws->Normal()),
                    pose);
    SetWithinLimits(dip_flex, 2.0 / 3.0 * pose->dofs[pip_flex] + 0.1 * draws->Normal(), pose);
    const DofInfo& abduction = GetDofInfo(mcp_abduction);
    const double reach = kSpreadDirection[finger] > 0 ? abduction.upper : -abduction.lower;
    const double flexed = std::sin(pose->dofs[mcp_flex]);
    SetWithinLimits(mcp_abduction,
                    kSpreadDirection[finger] * spread * reach * (1.0 - 0.8 * flexed * flexed) +
                        0.05 * draws->Normal(),
                    pose);
  }
  for (const int joint : {kThumbCmc, kThumbMcp, kThumbIp}) {
    for (const int dof : {FlexionDof(joint), AbductionDof(joint)}) {
      if (dof < 0) continue;
      const DofInfo& info = GetDofInfo(dof);
      pose->dofs[dof] = Lerp(info.lower, info.upper, draws->Uniform(0.05, 0.95));
    }
  }
}

// Camera-frame orientation of the hand frame. At zero the palm faces the camera with
// the fingers up (hand_pose.h).
Eigen::Matrix3d SampleOrientation(bool egocentric, bool palm_away, ItemDraws* draws) {
  using Eigen::AngleAxisd;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  if (egocentric) {
    // From the head: the back of the hand, fingers pointing away and up, some roll.
    return (AngleAxisd(draws->Uniform(-40, 40) * kDegree, z) *
            AngleAxisd(-draws->Uniform(20, 70) * kDegree, x) * AngleAxisd(M_PI, y))
        .toRotationMatrix();
  }
  const Eigen::Matrix3d facing = (AngleAxisd(draws->Uniform(-90, 90) * kDegree, z) *
                                  AngleAxisd(draws->Uniform(-60, 60) * kDegree, y) *
                                  AngleAxisd(draws->Uniform(-50, 50) * kDegree, x))
                                     .toRotationMatrix();
  return palm_away ? Eigen::Matrix3d(facing * AngleAxisd(M_PI, y)) : facing;
}

Primitive Wall(double depth_mm, ItemDraws* draws) {
  Primitive wall;
  wall.type = Primitive::Type::kPlane;
  wall.center = Eigen::Vector3d(0, 0, depth_mm);
  const Eigen::Vector3d tilt(draws->Uniform(-0.4, 0.4), draws->Uniform(-0.4, 0.4), -1.0);
  wall.normal = tilt.normalized();
  wall.object_id = kObjectBackground;
  return wall;
}

Primitive Sphere(const CameraIntrinsics& intrinsics, const DatasetConfig& config,
                 ItemDraws* draws) {
  Primitive sphere;
  sphere.type = Primitive::Type::kSphere;
  const double depth = draws->Uniform(config.distance_min_mm, config.distance_max_mm + 100.0);
  const Eigen::Vector3d ray = intrinsics.RayDirection(draws->Uniform(0, intrinsics.width),
                                                      draws->Uniform(0, intrinsics.height));
  sphere.center = ray * depth;
  sphere.radius = draws->Uniform(15.0, 50.0);
  return sphere;
}

}  // namespace

DatasetConfig DefaultDatasetConfig() {
  DatasetConfig config;
  config.sensor = LoadSensorProfile("senz3d");
  config.sensor.parameters.frame_drop_probability = 0.0;
  config.shapes = {
      Shape({}),
      Shape({{"length_mm", "160"}, {"palm_width_mm", "74"}, {"finger_thickness", "0.88"}}),
      Shape({{"length_mm", "205"}, {"palm_width_mm", "96"}, {"finger_thickness", "1.12"}}),
      Shape({{"length_mm", "180"},
             {"palm_width_mm", "78"},
             {"finger_thickness", "0.9"},
             {"index_length_ratio", "1.05"},
             {"pinky_length_ratio", "0.92"}})};
  return config;
}

DatasetSample SampleDatasetItem(const DatasetConfig& config, std::uint64_t index) {
  ItemDraws draws(config.seed, index);
  DatasetSample sample;
  sample.shape = std::min(static_cast<int>(draws.Uniform() * config.shapes.size()),
                          static_cast<int>(config.shapes.size()) - 1);
  sample.side = config.sides[std::min(static_cast<size_t>(draws.Uniform() * config.sides.size()),
                                      config.sides.size() - 1)];
  sample.egocentric = draws.Chance(config.egocentric_fraction);
  const bool palm_away = !sample.egocentric && draws.Chance(config.palm_away_fraction);
  HandPose& pose = sample.scene.hand_pose;
  SampleArticulation(&draws, &pose);
  const Eigen::Matrix3d rotation = SampleOrientation(sample.egocentric, palm_away, &draws);
  // The palm centre on the ray through a pixel of the image's central part, at the
  // sampled depth.
  const CameraIntrinsics& k = config.intrinsics;
  const double depth = draws.Uniform(config.distance_min_mm, config.distance_max_mm);
  const Eigen::Vector3d palm =
      k.RayDirection(draws.Uniform(0.3, 0.7) * k.width, draws.Uniform(0.3, 0.7) * k.height) * depth;
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = rotation;
  transform.translation() = palm - rotation * kPalmCentreInHand;
  pose.SetGlobalTransform(transform);
  if (draws.Chance(config.wall_probability)) {
    sample.scene.primitives.push_back(
        Wall(depth + draws.Uniform(config.wall_gap_min_mm, config.wall_gap_max_mm), &draws));
  }
  if (draws.Chance(config.sphere_probability)) {
    sample.scene.primitives.push_back(Sphere(k, config, &draws));
  }
  return sample;
}

struct DatasetGenerator::Worker::Cameras {
  std::vector<std::unique_ptr<SimulatedCamera>> by_rig;  // as generator.rigs_
  CapturedFrame captured;
};

struct DatasetGenerator::RigSlot {
  std::once_flag built;
  std::unique_ptr<const HandRig> rig;
};

DatasetGenerator::DatasetGenerator(DatasetConfig config) : config_(std::move(config)) {
  if (config_.shapes.empty() || config_.sides.empty()) {
    throw InputError("dataset config: needs at least one shape and one side");
  }
  config_.sensor.parameters.frame_drop_probability = 0.0;  // every item has depth
  rigs_.resize(2 * config_.shapes.size());
  for (std::unique_ptr<RigSlot>& rig : rigs_) rig = std::make_unique<RigSlot>();
}

DatasetGenerator::~DatasetGenerator() = default;

const HandRig& DatasetGenerator::Rig(size_t slot) const {
  RigSlot& rig = *rigs_[slot];
  // A rig is a pure function of its shape and side: whichever thread builds it.
  std::call_once(rig.built, [&] {
    const Side side = slot % 2 == 1 ? Side::kLeft : Side::kRight;
    rig.rig = std::make_unique<const HandRig>(
        BuildRig(GenerateHandMesh(config_.shapes[slot / 2].shape, side), side));
  });
  return *rig.rig;
}

DatasetGenerator::Worker::Worker(const DatasetGenerator& generator)
    : generator_(generator), cameras_(std::make_unique<Cameras>()) {
  cameras_->by_rig.resize(generator.rigs_.size());
}

DatasetGenerator::Worker::~Worker() = default;

void DatasetGenerator::Worker::Make(std::uint64_t index, DatasetItem* item) {
  const DatasetConfig& config = generator_.config_;
  item->index = index;
  item->sample = SampleDatasetItem(config, index);
  const size_t slot = 2 * item->sample.shape + (item->sample.side == Side::kLeft ? 1 : 0);
  std::unique_ptr<SimulatedCamera>& camera = cameras_->by_rig[slot];
  if (!camera) {
    camera = std::make_unique<SimulatedCamera>(generator_.Rig(slot), config.intrinsics,
                                               config.sensor.parameters, config.seed);
    // The renderer builds its BVH at the first frame and only refits it later, and a
    // ray through a shared triangle edge may take either triangle depending on the
    // tree. So the first frame is always the open hand 400 mm in front of the camera,
    // never the first item this worker happens to make: the tree, and so every item,
    // is the same whichever worker, thread or shard makes it.
    SceneState canonical;
    Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
    transform.translation() = Eigen::Vector3d(0.0, 50.0, 400.0);
    canonical.hand_pose.SetGlobalTransform(transform);
    camera->Capture(canonical, 0, 0.0, &cameras_->captured);
  }
  // The item index is the sensor's frame index: its noise is the item's own.
  camera->Capture(item->sample.scene, static_cast<std::uint32_t>(index), 0.0, &cameras_->captured);
  item->depth = cameras_->captured.sensor.depth.clone();
  item->labels = cameras_->captured.ideal.labels.clone();
  item->truth = cameras_->captured.truth;
}

}  // namespace handloop::sim

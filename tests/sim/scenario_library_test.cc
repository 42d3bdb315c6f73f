// The scenario library (scenarios/*.yaml, issue 5): every file parses, the required
// scenarios exist, and each does what its name promises, measured on the ground truth
// the harness would score against: fingertip speeds of the slow and fast Dexter1
// analogs, the spin of fast_rotation, the depth range of distance_sweep, the time out
// of view of exit_reenter, the first pose of cold_start_fist, and so on.
//
// Speeds are measured like the harness's report: keypoints by forward kinematics of the
// scenario's rig at the frame times t_i = i / fps, in the camera frame, and per tip and
// frame |p_i - p_(i-1)| * fps, pooled over the five tips and all frames.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "sim/hand_pose.h"
#include "sim/hand_rig.h"
#include "sim/harness_metrics.h"
#include "sim/input_error.h"
#include "sim/mesh_generator.h"
#include "sim/motion.h"
#include "sim/rig_io.h"
#include "sim/scenario.h"
#include "sim/skinning.h"
#include "tests/sim/test_helpers.h"

namespace handloop::sim {
namespace {

namespace fs = std::filesystem;

using testing::kDeg;
const fs::path kLibrary = fs::path(HANDLOOP_SOURCE_DIR) / "scenarios";

// DESIGN.md: "fast" reaches the 95th-percentile fingertip speed of the real recordings.
constexpr double kFastP95 = 0.9;  // m/s
// Slow variants sit near the recordings' typical speeds: moving, but well below fast.
constexpr double kSlowP95Min = 0.2;

const std::vector<std::string> kDexterSequences = {"adbadd", "fingercount", "fingerwave", "flexex1",
                                                   "pinch",  "random",      "tigergrasp"};
const std::vector<std::string> kSpecialScenarios = {
    "fast_rotation",   "occlusion_object", "self_occlusion_side_view",
    "egocentric_walk", "exit_reenter",     "distance_sweep",
    "small_hand",      "large_hand",       "harsh_noise",
    "cold_start_fist"};

std::vector<fs::path> LibraryFiles() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kLibrary)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Every library file that parses, by name (failures are reported by EveryFileParses).
const std::map<std::string, Scenario>& Library() {
  static const auto* library = [] {
    auto* result = new std::map<std::string, Scenario>;
    for (const fs::path& file : LibraryFiles()) {
      try {
        Scenario scenario = LoadScenario(file);
        result->emplace(scenario.name, std::move(scenario));
      } catch (const InputError&) {
      }
    }
    return result;
  }();
  return *library;
}

const Scenario* Find(const std::string& name) {
  const auto it = Library().find(name);
  return it == Library().end() ? nullptr : &it->second;
}

// The rig a scenario's hand has; generated meshes are cached by side and shape (mesh
// generation takes about a second).
const HandRig& RigOf(const Scenario& scenario) {
  static auto* rigs = new std::map<std::string, std::unique_ptr<HandRig>>;
  std::string key = scenario.hand.side == Side::kLeft ? "left" : "right";
  if (!scenario.hand.mesh_file.empty()) {
    key += " file " + scenario.hand.mesh_file.string();
  } else {
    for (const std::string& shape_key : scenario.hand.shape_keys) key += " " + shape_key;
  }
  auto& rig = (*rigs)[key];
  if (!rig) {
    if (!scenario.hand.mesh_file.empty()) {
      RigLoadOptions options;
      options.side = scenario.hand.side;
      rig = std::make_unique<HandRig>(LoadHandRig(scenario.hand.mesh_file.string(), options));
    } else {
      rig = std::make_unique<HandRig>(
          BuildRig(GenerateHandMesh(scenario.hand.shape, scenario.hand.side), scenario.hand.side));
    }
  }
  return *rig;
}

// The ground truth of every frame of a scenario, in the camera frame.
struct Truth {
  std::vector<std::array<Eigen::Vector3d, kNumKeypoints>> keypoints;
  std::vector<Eigen::Matrix3d> hand_rotation;  // camera from hand frame
  std::vector<double> tip_speeds;              // m/s, pooled over tips and frames
  std::vector<double> angular_speeds;          // deg/s of the hand frame, per frame step
  double tip_p50 = 0.0;
  double tip_p95 = 0.0;
};

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double index = p / 100.0 * (values.size() - 1);
  const size_t low = static_cast<size_t>(std::floor(index));
  const size_t high = std::min(low + 1, values.size() - 1);
  return values[low] + (index - low) * (values[high] - values[low]);
}

const Truth& TruthOf(const Scenario& scenario) {
  static auto* cache = new std::map<std::string, Truth>;
  auto it = cache->find(scenario.name);
  if (it != cache->end()) return it->second;
  Truth truth;
  const HandRig& rig = RigOf(scenario);
  const ScenarioScene scene(scenario);
  for (int frame = 0; frame < scene.frame_count(); ++frame) {
    const SceneState state = scene.At(scene.FrameTime(frame));
    const PosedSkeleton skeleton = PoseSkeleton(rig, state.hand_pose, state.camera_from_world);
    truth.keypoints.push_back(Keypoints(skeleton));
    truth.hand_rotation.push_back(state.camera_from_world.linear() *
                                  state.hand_pose.GlobalTransform().linear());
  }
  const double fps = scenario.fps;
  for (size_t i = 1; i < truth.keypoints.size(); ++i) {
    for (int tip : {4, 8, 12, 16, 20}) {
      truth.tip_speeds.push_back((truth.keypoints[i][tip] - truth.keypoints[i - 1][tip]).norm() *
                                 fps / 1000.0);
    }
    const Eigen::AngleAxisd turn(truth.hand_rotation[i] * truth.hand_rotation[i - 1].transpose());
    truth.angular_speeds.push_back(turn.angle() / kDeg * fps);
  }
  truth.tip_p50 = Percentile(truth.tip_speeds, 50);
  truth.tip_p95 = Percentile(truth.tip_speeds, 95);
  return cache->emplace(scenario.name, std::move(truth)).first->second;
}

bool InImage(const Scenario& scenario, const Eigen::Vector3d& point, double margin_px = 0.0) {
  if (point.z() <= 0.0) return false;
  const CameraIntrinsics& k = scenario.camera.intrinsics;
  const Eigen::Vector2d pixel = k.Project(point);
  return pixel.x() >= -margin_px && pixel.x() <= k.width + margin_px && pixel.y() >= -margin_px &&
         pixel.y() <= k.height + margin_px;
}

// Out of view: no keypoint projects within 10 pixels of the image, or the whole hand
// is beyond the sensor's far limit.
bool HandOutOfView(const Scenario& scenario, const std::array<Eigen::Vector3d, kNumKeypoints>& kp) {
  bool any_in_image = false, all_beyond_far = true;
  for (const Eigen::Vector3d& point : kp) {
    any_in_image = any_in_image || InImage(scenario, point, 10.0);
    all_beyond_far = all_beyond_far && point.z() > scenario.sensor.profile.parameters.far_limit_mm;
  }
  return !any_in_image || all_beyond_far;
}

TEST(ScenarioLibraryTest, EveryFileParses) {
  const std::vector<fs::path> files = LibraryFiles();
  ASSERT_FALSE(files.empty()) << kLibrary;
  std::set<std::string> names;
  for (const fs::path& file : files) {
    try {
      const Scenario scenario = LoadScenario(file);
      EXPECT_EQ(scenario.name, file.stem().string()) << file << ": name and file name differ";
      EXPECT_TRUE(names.insert(scenario.name).second) << file << ": name used twice";
      EXPECT_FALSE(scenario.description.empty()) << file << ": no description";
      EXPECT_EQ(scenario.fps, 60.0) << file;
    } catch (const InputError& error) {
      ADD_FAILURE() << error.what();
    }
  }
  EXPECT_EQ(Library().size(), files.size());
}

TEST(ScenarioLibraryTest, RequiredScenariosExist) {
  int expecting_pass = 0;
  for (const auto& [name, scenario] : Library()) expecting_pass += scenario.expect_pass;
  EXPECT_GE(expecting_pass, 24);
  for (const std::string& sequence : kDexterSequences) {
    for (const char* variant : {"_slow", "_fast"}) {
      const Scenario* scenario = Find(sequence + variant);
      ASSERT_NE(scenario, nullptr) << sequence + variant << " is missing";
      EXPECT_TRUE(scenario->expect_pass) << scenario->name;
    }
  }
  for (const std::string& name : kSpecialScenarios) {
    const Scenario* scenario = Find(name);
    ASSERT_NE(scenario, nullptr) << name << " is missing";
    EXPECT_TRUE(scenario->expect_pass) << name;
  }
}

// A scenario written to fail proves the criteria can fail; it needs criteria to fail.
TEST(ScenarioLibraryTest, ScenariosExpectedToFailHaveCriteria) {
  int expecting_fail = 0;
  for (const auto& [name, scenario] : Library()) {
    if (scenario.expect_pass) continue;
    ++expecting_fail;
    EXPECT_FALSE(scenario.criteria.empty()) << name;
    for (const Criterion& criterion : scenario.criteria) {
      EXPECT_FALSE(criterion.optional.value_or(IsWallClockMetric(criterion.metric))) << name;
    }
  }
  EXPECT_GE(expecting_fail, 1);
}

// The suite has to stay cheap: the tracker and renderer cost about 3-4 ms per frame
// and the whole suite has 3 minutes on a 2-core machine (issue 5).
TEST(ScenarioLibraryTest, SuiteStaysSmall) {
  int frames = 0;
  for (const auto& [name, scenario] : Library()) {
    EXPECT_LE(scenario.FrameCount(), 300) << name;
    frames += scenario.FrameCount();
  }
  EXPECT_LE(frames, 6000);
  std::printf("scenario library: %zu scenarios, %d frames\n", Library().size(), frames);
}

// The hand works in the tracker's volume (150-600 mm), mostly at 300-450 mm, and in
// view, apart from the scenarios whose point is to leave it.
TEST(ScenarioLibraryTest, HandStaysInTheWorkingVolume) {
  for (const auto& [name, scenario] : Library()) {
    const Truth& truth = TruthOf(scenario);
    std::vector<double> depths;
    int in_view = 0;
    for (const auto& keypoints : truth.keypoints) {
      depths.push_back(keypoints[0].z());
      in_view += InImage(scenario, keypoints[0]) && InImage(scenario, keypoints[9]);
    }
    const double median = Percentile(depths, 50);
    EXPECT_GE(median, 300.0) << name;
    EXPECT_LE(median, 450.0) << name;
    if (name == "exit_reenter") continue;
    EXPECT_GE(*std::min_element(depths.begin(), depths.end()), 130.0) << name;
    EXPECT_LE(*std::max_element(depths.begin(), depths.end()), 620.0) << name;
    EXPECT_GE(in_view, 0.9 * truth.keypoints.size()) << name << ": wrist or middle MCP out of view";
  }
}

TEST(ScenarioLibraryTest, FastAndSlowVariantsHaveTheirSpeeds) {
  // The table the library's README shows: speeds in m/s, the wrist's depth range in mm,
  // and the share of frames with all five fingertips inside the image.
  std::printf("%-26s %6s %6s %8s %8s %10s %9s\n", "scenario", "frames", "dur_s", "tip_p50",
              "tip_p95", "wrist_z", "tips_in");
  for (const auto& [name, scenario] : Library()) {
    const Truth& truth = TruthOf(scenario);
    double z_min = 1e9, z_max = -1e9;
    int tips_in = 0;
    for (const auto& keypoints : truth.keypoints) {
      z_min = std::min(z_min, keypoints[0].z());
      z_max = std::max(z_max, keypoints[0].z());
      bool all = true;
      for (int tip : {4, 8, 12, 16, 20}) all = all && InImage(scenario, keypoints[tip]);
      tips_in += all;
    }
    std::printf("%-26s %6d %6.2f %8.3f %8.3f %4.0f-%-5.0f %8.0f%%\n", name.c_str(),
                scenario.FrameCount(), scenario.duration_s, truth.tip_p50, truth.tip_p95, z_min,
                z_max, 100.0 * tips_in / truth.keypoints.size());
  }
  for (const std::string& sequence : kDexterSequences) {
    const Scenario* fast = Find(sequence + "_fast");
    const Scenario* slow = Find(sequence + "_slow");
    ASSERT_TRUE(fast && slow) << sequence;
    EXPECT_GE(TruthOf(*fast).tip_p95, kFastP95) << fast->name;
    EXPECT_LT(TruthOf(*slow).tip_p95, kFastP95) << slow->name;
    EXPECT_GE(TruthOf(*slow).tip_p95, kSlowP95Min) << slow->name;
  }
}

TEST(ScenarioLibraryTest, FastRotationSpinsAtLeast360DegreesPerSecond) {
  const Scenario* scenario = Find("fast_rotation");
  ASSERT_NE(scenario, nullptr);
  const Truth& truth = TruthOf(*scenario);
  const double peak = *std::max_element(truth.angular_speeds.begin(), truth.angular_speeds.end());
  const auto fast_steps = std::count_if(truth.angular_speeds.begin(), truth.angular_speeds.end(),
                                        [](double speed) { return speed >= 360.0; });
  std::printf("fast_rotation: peak %.0f deg/s, %.2f s at >= 360 deg/s\n", peak,
              fast_steps / scenario->fps);
  EXPECT_GE(peak, 360.0);
  EXPECT_GE(fast_steps / scenario->fps, 0.5);  // a sustained spin, not a flick
}

TEST(ScenarioLibraryTest, DistanceSweepGoesFrom150To600MmAndBack) {
  const Scenario* scenario = Find("distance_sweep");
  ASSERT_NE(scenario, nullptr);
  const Truth& truth = TruthOf(*scenario);
  std::vector<double> depths;
  for (const auto& keypoints : truth.keypoints) depths.push_back(keypoints[0].z());
  const auto [low, high] = std::minmax_element(depths.begin(), depths.end());
  std::printf("distance_sweep: wrist depth %.0f to %.0f mm\n", *low, *high);
  EXPECT_NEAR(*low, 150.0, 20.0);
  EXPECT_NEAR(*high, 600.0, 20.0);
  // ... and back: it ends where the working depth is, well away from both extremes.
  EXPECT_GT(depths.back(), *low + 100.0);
  EXPECT_LT(depths.back(), *high - 100.0);
}

TEST(ScenarioLibraryTest, ExitReenterLeavesTheViewForASecondAndReturns) {
  const Scenario* scenario = Find("exit_reenter");
  ASSERT_NE(scenario, nullptr);
  const Truth& truth = TruthOf(*scenario);
  int longest = 0, run = 0, first_out = -1, last_out = -1;
  for (size_t i = 0; i < truth.keypoints.size(); ++i) {
    const bool out = HandOutOfView(*scenario, truth.keypoints[i]);
    run = out ? run + 1 : 0;
    longest = std::max(longest, run);
    if (out && first_out < 0) first_out = static_cast<int>(i);
    if (out) last_out = static_cast<int>(i);
  }
  std::printf("exit_reenter: out of view %.2f s (frames %d-%d of %zu)\n", longest / scenario->fps,
              first_out, last_out, truth.keypoints.size());
  EXPECT_GE(longest / scenario->fps, 1.0);
  ASSERT_GE(first_out, 0);
  // In view before, back in view after, with time left to measure the recovery.
  EXPECT_GE(first_out / scenario->fps, 0.5);
  EXPECT_GE((truth.keypoints.size() - 1 - last_out) / scenario->fps, 1.0);
  EXPECT_FALSE(HandOutOfView(*scenario, truth.keypoints.front()));
  EXPECT_FALSE(HandOutOfView(*scenario, truth.keypoints.back()));
  EXPECT_TRUE(InImage(*scenario, truth.keypoints.back()[0]));
}

TEST(ScenarioLibraryTest, ColdStartFistStartsClosed) {
  const Scenario* scenario = Find("cold_start_fist");
  ASSERT_NE(scenario, nullptr);
  const HandPose first = ScenarioScene(*scenario).HandPoseAt(0.0);
  const HandPose fist = NamedPoseOrThrow("fist");
  for (int dof = kNumGlobalDofs; dof < kNumDofs; ++dof) {
    EXPECT_NEAR(first.dofs[dof], fist.dofs[dof], 1e-9) << GetDofInfo(dof).name;
  }
  // And holds it for the first frames, so the tracker has to start from a fist.
  const HandPose later = ScenarioScene(*scenario).HandPoseAt(0.25);
  for (int dof = kNumGlobalDofs; dof < kNumDofs; ++dof) {
    EXPECT_NEAR(later.dofs[dof], fist.dofs[dof], 5 * kDeg) << GetDofInfo(dof).name;
  }
}

TEST(ScenarioLibraryTest, HarshNoiseUsesTheHarshProfile) {
  const Scenario* scenario = Find("harsh_noise");
  ASSERT_NE(scenario, nullptr);
  EXPECT_EQ(scenario->sensor.profile.name, "senz3d_harsh");
}

TEST(ScenarioLibraryTest, SmallAndLargeHandsAreOtherShapesFittedPerUser) {
  const HandShape average;
  const Scenario* small = Find("small_hand");
  const Scenario* large = Find("large_hand");
  ASSERT_TRUE(small && large);
  EXPECT_LE(small->hand.shape.length_mm, average.length_mm - 15.0);
  EXPECT_LT(small->hand.shape.palm_width_mm, average.palm_width_mm);
  EXPECT_GE(large->hand.shape.length_mm, average.length_mm + 15.0);
  EXPECT_GT(large->hand.shape.palm_width_mm, average.palm_width_mm);
  for (const Scenario* scenario : {small, large}) {
    EXPECT_TRUE(scenario->hand.mesh_file.empty()) << scenario->name;
    const auto it = scenario->tracker.find("fit_hand_shape");
    ASSERT_NE(it, scenario->tracker.end()) << scenario->name;
    EXPECT_EQ(it->second, "true") << scenario->name;
  }
}

TEST(ScenarioLibraryTest, OcclusionObjectPassesBetweenCameraAndHand) {
  const Scenario* scenario = Find("occlusion_object");
  ASSERT_NE(scenario, nullptr);
  ASSERT_FALSE(scenario->occluders.empty());
  const ScenarioScene scene(*scenario);
  const Truth& truth = TruthOf(*scenario);
  // Some frame has an occluder nearer than the hand, on the line of sight to the
  // middle MCP (the palm centre, near enough), and some frame has none in the way.
  int covered = 0;
  for (int frame = 0; frame < scene.frame_count(); ++frame) {
    const SceneState state = scene.At(scene.FrameTime(frame));
    const Eigen::Vector3d target = truth.keypoints[frame][9];
    bool blocked = false;
    for (const Primitive& primitive : state.primitives) {
      if (primitive.type == Primitive::Type::kPlane) continue;
      const Eigen::Vector3d centre = state.camera_from_world * primitive.center;
      // Distance of the occluder's centre from the ray to the target, and its depth.
      const Eigen::Vector3d ray = target.normalized();
      const double along = centre.dot(ray);
      const double off = (centre - along * ray).norm();
      blocked = blocked || (along > 0.0 && along < target.norm() - 20.0 && off < 30.0);
    }
    covered += blocked;
  }
  std::printf("occlusion_object: palm centre covered in %d of %d frames\n", covered,
              scene.frame_count());
  EXPECT_GE(covered, 8);
  EXPECT_LT(covered, scene.frame_count() / 2);
}

TEST(ScenarioLibraryTest, SideViewShowsTheHandEdgeOn) {
  const Scenario* scenario = Find("self_occlusion_side_view");
  ASSERT_NE(scenario, nullptr);
  const Truth& truth = TruthOf(*scenario);
  // The palm normal (hand frame z) is mostly across the line of sight.
  int edge_on = 0;
  for (size_t i = 0; i < truth.keypoints.size(); ++i) {
    const Eigen::Vector3d normal = truth.hand_rotation[i].col(2);
    const Eigen::Vector3d sight = truth.keypoints[i][9].normalized();
    edge_on += std::abs(normal.dot(sight)) < std::sin(35 * kDeg);
  }
  EXPECT_GE(edge_on, 0.8 * truth.keypoints.size());
}

TEST(ScenarioLibraryTest, EgocentricWalkMovesTheCamera) {
  const Scenario* scenario = Find("egocentric_walk");
  ASSERT_NE(scenario, nullptr);
  ASSERT_TRUE(scenario->camera.egocentric.has_value());
  const ScenarioScene scene(*scenario);
  const Eigen::Vector3d start = scene.WorldFromCameraAt(0.0).translation();
  double travel = 0.0;
  for (int frame = 0; frame < scene.frame_count(); ++frame) {
    travel = std::max(
        travel, (scene.WorldFromCameraAt(scene.FrameTime(frame)).translation() - start).norm());
  }
  EXPECT_GE(travel, 10.0);
}

// The fault scenarios (scenarios/faults/, issue 7): each parses, injects at least one
// fault, stays short, and gates on recovery.
TEST(ScenarioLibraryTest, FaultScenariosInjectFaultsAndGateOnRecovery) {
  std::set<FaultKind> kinds;
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kLibrary / "faults")) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    SCOPED_TRACE(entry.path().string());
    const Scenario scenario = LoadScenario(entry.path());
    EXPECT_EQ(scenario.name, entry.path().stem().string());
    EXPECT_TRUE(scenario.expect_pass);
    EXPECT_LE(scenario.FrameCount(), 300);
    ASSERT_FALSE(scenario.faults.empty());
    for (const Fault& fault : scenario.faults) kinds.insert(fault.kind);
    std::set<std::string> gated;
    for (const Criterion& criterion : scenario.criteria) {
      if (!criterion.optional.value_or(IsWallClockMetric(criterion.metric))) {
        gated.insert(criterion.metric);
      }
    }
    for (const char* metric : {"faults_unrecovered", "fault_recovery_frames_max",
                               "fault_frames_lost", "tip_error_mm_after_faults_mean"}) {
      EXPECT_TRUE(gated.count(metric)) << metric;
    }
  }
  EXPECT_EQ(files, 5);
  EXPECT_EQ(kinds.size(), 5u);  // every kind of fault
}

}  // namespace
}  // namespace handloop::sim

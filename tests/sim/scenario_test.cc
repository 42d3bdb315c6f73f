#include "sim/scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "sim/input_error.h"
#include "tests/sim/test_helpers.h"

namespace handloop::sim {
namespace {

using testing::InputErrorMessage;

using ::testing::HasSubstr;

using testing::kDeg;
const std::string kExamples = std::string(HANDLOOP_SOURCE_DIR) + "/scenarios/examples/";

// The smallest valid scenario, with `extra` appended at the top level.
std::string Minimal(const std::string& extra = "") {
  return "name: minimal\nduration_s: 1\nmotion:\n  keyframes:\n    - {t: 0, pose: open}\n" + extra;
}

TEST(ScenarioTest, CompleteExampleParsesEveryKey) {
  const Scenario s = LoadScenario(kExamples + "complete.yaml");
  EXPECT_EQ(s.name, "complete_example");
  EXPECT_THAT(s.description, HasSubstr("walking camera"));
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.fps, 30.0);
  EXPECT_EQ(s.duration_s, 4.0);
  EXPECT_EQ(s.FrameCount(), 120);

  EXPECT_TRUE(s.hand.mesh_file.empty());
  EXPECT_EQ(s.hand.side, Side::kLeft);
  EXPECT_EQ(s.hand.shape.length_mm, 170.0);
  EXPECT_EQ(s.hand.shape.palm_width_mm, 78.0);
  EXPECT_EQ(s.hand.shape.finger_thickness, 0.9);
  EXPECT_EQ(s.hand.shape.finger_length_ratio[kIndex], 1.05);
  EXPECT_EQ(s.hand.shape_keys.size(), 4u);

  EXPECT_EQ(s.camera.intrinsics_name, "custom");
  EXPECT_EQ(s.camera.intrinsics.width, 320);
  EXPECT_EQ(s.camera.intrinsics.fy, 230.494);
  EXPECT_EQ(s.camera.placement.position_mm, Eigen::Vector3d(0, -50, 0));
  EXPECT_NEAR(s.camera.placement.rotation_rad.x(), 10 * kDeg, 1e-12);
  ASSERT_TRUE(s.camera.egocentric.has_value());
  EXPECT_EQ(s.camera.egocentric->step_frequency_hz, 1.8);
  EXPECT_EQ(s.camera.egocentric->bob_amplitude_mm, 15.0);
  EXPECT_EQ(s.camera.egocentric->sway_amplitude_mm, 10.0);
  EXPECT_NEAR(s.camera.egocentric->nod_amplitude_rad, 1 * kDeg, 1e-12);
  EXPECT_NEAR(s.camera.egocentric->yaw_drift_rad, 4 * kDeg, 1e-12);
  EXPECT_EQ(s.camera.egocentric->yaw_drift_correlation_s, 2.0);
  EXPECT_EQ(s.camera.egocentric->seed, 11u);

  EXPECT_EQ(s.sensor.profile.name, "senz3d");
  EXPECT_EQ(s.sensor.profile.parameters.depth_noise_mm_at_300mm, 1.2);
  EXPECT_EQ(s.sensor.profile.parameters.frame_drop_probability, 0.01);
  EXPECT_EQ(s.sensor.profile.overrides, (std::vector<std::string>{"depth_noise_mm_at_300mm=1.2",
                                                                  "frame_drop_probability=0.01"}));

  ASSERT_EQ(s.planes.size(), 2u);
  EXPECT_EQ(s.planes[0].point_mm, Eigen::Vector3d(0, 0, 700));
  EXPECT_EQ(s.planes[1].point_mm, Eigen::Vector3d(0, 250, 0));
  EXPECT_EQ(s.planes[1].normal, Eigen::Vector3d(0, -1, 0));
  ASSERT_EQ(s.occluders.size(), 3u);
  EXPECT_EQ(s.occluders[0].type, Primitive::Type::kSphere);
  EXPECT_EQ(s.occluders[0].radius_mm, 35.0);
  EXPECT_EQ(s.occluders[0].times_s, (std::vector<double>{1.0, 2.5}));
  EXPECT_FALSE(s.occluders[0].linear);
  EXPECT_EQ(s.occluders[1].type, Primitive::Type::kBox);
  EXPECT_EQ(s.occluders[1].size_mm, Eigen::Vector3d(40, 120, 20));
  EXPECT_EQ(s.occluders[1].times_s.size(), 3u);
  EXPECT_EQ(s.occluders[2].type, Primitive::Type::kCapsule);
  EXPECT_EQ(s.occluders[2].length_mm, 120.0);
  EXPECT_EQ(s.occluders[2].positions_mm[0], Eigen::Vector3d(-180, 60, 380));

  const ScenarioMotion& m = s.motion;
  ASSERT_EQ(m.keyframes.size(), 4u);
  EXPECT_EQ(m.keyframes[1].time_s, 1.0);
  const HandPose pinch = *FindNamedPose("pinch");
  EXPECT_EQ(m.keyframes[1].pose.dofs[*FindDof("thumb_cmc_flex")],
            pinch.dofs[*FindDof("thumb_cmc_flex")]);
  EXPECT_NEAR(m.keyframes[1].pose.dofs[*FindDof("index_mcp_abd")], 5 * kDeg, 1e-12);
  // Position and rotation carry over from the previous keyframe.
  EXPECT_EQ(m.keyframes[1].pose.dofs[2], 400.0);
  EXPECT_EQ(m.keyframes[2].pose.dofs[0], 20.0);
  EXPECT_NEAR(m.keyframes[2].pose.dofs[4], 30 * kDeg, 1e-12);
  EXPECT_EQ(m.keyframes[3].pose.dofs[0], 20.0);
  EXPECT_EQ(m.keyframes[3].where.line, 54);
  ASSERT_EQ(m.oscillations.size(), 2u);
  EXPECT_EQ(m.oscillations[0].dofs, std::vector<int>{*FindDof("index_mcp_flex")});
  EXPECT_NEAR(m.oscillations[0].amplitude_rad, 20 * kDeg, 1e-12);
  EXPECT_EQ(m.oscillations[0].frequency_hz, 2.0);
  EXPECT_NEAR(m.oscillations[0].phase_rad, 90 * kDeg, 1e-12);
  EXPECT_EQ(m.oscillations[0].end_s, 3.0);
  EXPECT_EQ(m.oscillations[1].amplitude_mm, 30.0);
  EXPECT_EQ(m.oscillations[1].end_s, 4.0);  // default: the scenario's end
  ASSERT_EQ(m.random_walks.size(), 1u);
  EXPECT_EQ(m.random_walks[0].dofs.size(), 20u);
  EXPECT_EQ(m.random_walks[0].seed, 3u);
  EXPECT_EQ(m.random_walks[0].correlation_s, 0.4);
  EXPECT_EQ(m.random_walks[0].ramp_s, 0.3);
  ASSERT_EQ(m.rotations.size(), 1u);
  EXPECT_EQ(m.rotations[0].axis, Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(m.rotations[0].rad_per_s, 90 * kDeg, 1e-12);
  ASSERT_EQ(m.leave_views.size(), 1u);
  EXPECT_EQ(m.leave_views[0].direction, Eigen::Vector3d::UnitX());
  EXPECT_EQ(m.leave_views[0].distance_mm, 400.0);

  EXPECT_EQ(s.tracker,
            (std::map<std::string, std::string>{{"fit_hand_scale", "true"}, {"particles", "4"}}));
  ASSERT_EQ(s.criteria.size(), 3u);
  EXPECT_EQ(s.criteria[1].metric, "pct_frames_tip_error_below_mm.20");
  EXPECT_EQ(*s.criteria[1].min, 60.0);
  EXPECT_FALSE(s.criteria[1].max);
  EXPECT_EQ(s.criteria[2].optional, true);
  EXPECT_EQ(s.criteria[0].optional, std::nullopt);  // unset: the harness decides
  EXPECT_THAT(s.criteria[0].where.Text(), HasSubstr("complete.yaml:70"));
  EXPECT_TRUE(s.expect_pass);
}

TEST(ScenarioTest, CriterionOptionalIsUnsetUnlessGiven) {
  const Scenario s = ParseScenario(Minimal("criteria:\n"
                                           "  tip_error_mm_mean: {max: 3}\n"
                                           "  tracker_ms_p95: {max: 9, optional: false}\n"
                                           "  frames_lost: {max: 1, optional: true}\n"),
                                   "mem.yaml");
  ASSERT_EQ(s.criteria.size(), 3u);
  EXPECT_EQ(s.criteria[0].optional, std::nullopt);
  EXPECT_EQ(s.criteria[1].optional, false);
  EXPECT_EQ(s.criteria[2].optional, true);
}

TEST(ScenarioTest, SecondExampleAndDefaults) {
  const Scenario s = LoadScenario(kExamples + "pinch_fast.yaml");
  EXPECT_EQ(s.fps, 60.0);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.hand.mesh_file.filename(), "hand_right.glb");
  EXPECT_FALSE(s.camera.egocentric);
  EXPECT_EQ(s.sensor.profile.name, "senz3d");
  ASSERT_EQ(s.criteria.size(), 1u);
  EXPECT_EQ(s.criteria[0].metric, "tip_error_mm_mean");
  EXPECT_EQ(s.criteria[0].where.line, 22);

  const Scenario minimal = ParseScenario(Minimal("expect: fail\n"), "mem.yaml");
  EXPECT_FALSE(minimal.expect_pass);
  EXPECT_EQ(minimal.sensor.profile.parameters, LoadSensorProfile("senz3d").parameters);
  EXPECT_EQ(minimal.motion.keyframes[0].pose.dofs[2], 400.0);
  EXPECT_EQ(minimal.FrameCount(), 60);
}

struct BadCase {
  const char* what;
  std::string text;
  std::string location;  // "file:line"
  std::string key;       // in the message
};

TEST(ScenarioTest, BadInputIsRefusedWithFileLineAndKey) {
  const std::string keyframes = "motion:\n  keyframes:\n    - {t: 0, pose: open}\n";
  const std::vector<BadCase> cases = {
      {"unknown top-level key", Minimal("colour: red\n"), "bad.yaml:6:", "colour"},
      {"unknown nested key", Minimal("hand:\n  side: left\n  sise: 3\n"), "bad.yaml:8:", "sise"},
      {"unknown key in a list item",
       Minimal("scene:\n  planes:\n    - {distance_mm: 600, colour: 3}\n"),
       "bad.yaml:8:", "colour"},
      {"wrong type", Minimal("fps: [60]\n"), "bad.yaml:6:", "fps"},
      {"wrong type nested", Minimal("camera:\n  path: {type: static, position_mm: 5}\n"),
       "bad.yaml:7:", "camera.path.position_mm"},
      {"out of range", Minimal("fps: 5000\n"), "bad.yaml:6:", "fps"},
      {"zero fps", Minimal("fps: 0\n"), "bad.yaml:6:", "fps"},
      {"bad name", "name: Big Name\nduration_s: 1\n" + keyframes, "bad.yaml:1:", "name"},
      {"unknown pose", "name: a\nduration_s: 1\nmotion:\n  keyframes:\n    - {t: 0, pose: wave}\n",
       "bad.yaml:5:", "motion.keyframes[0].pose"},
      {"unknown DOF",
       "name: a\nduration_s: 1\nmotion:\n  keyframes:\n    - t: 0\n      dofs: {index_flex: 3}\n",
       "bad.yaml:6:", "index_flex"},
      {"DOF outside its limits",
       "name: a\nduration_s: 1\nmotion:\n  keyframes:\n    - {t: 0, dofs: {index_pip_flex: 170}}\n",
       "bad.yaml:5:", "index_pip_flex"},
      {"unknown generator DOF",
       Minimal("  oscillate:\n    - {dofs: [toes], amplitude_deg: 3, frequency_hz: 1}\n"),
       "bad.yaml:7:", "toes"},
      {"unknown sensor key", Minimal("sensor:\n  set: {noise: 3}\n"), "bad.yaml:7:", "noise"},
      {"sensor value out of range", Minimal("sensor:\n  set: {supersample: 99}\n"),
       "bad.yaml:7:", "supersample"},
      {"unknown sensor profile", Minimal("sensor:\n  profile: kinect\n"), "bad.yaml:7:", "kinect"},
      {"missing mesh file", Minimal("hand:\n  mesh: no_such_hand.glb\n"),
       "bad.yaml:7:", "hand.mesh"},
      {"shape key out of range", Minimal("hand:\n  shape: {length_mm: 20}\n"),
       "bad.yaml:7:", "length_mm"},
      {"bad YAML syntax", "name: a\nduration_s: [1\nmotion: {}\n", "bad.yaml:", ""},
      {"non-increasing keyframes",
       "name: a\nduration_s: 2\nmotion:\n  keyframes:\n    - {t: 1, pose: open}\n"
       "    - {t: 1, pose: fist}\n",
       "bad.yaml:6:", "motion.keyframes[1].t"},
      {"keyframe after the end",
       "name: a\nduration_s: 2\nmotion:\n  keyframes:\n    - {t: 3, pose: open}\n",
       "bad.yaml:5:", "motion.keyframes[0].t"},
      {"missing required key", "name: a\n" + keyframes, "bad.yaml:1:", "duration_s"},
      {"missing motion", "name: a\nduration_s: 1\n", "bad.yaml:1:", "motion"},
      {"duplicate key", Minimal("fps: 30\nfps: 60\n"), "bad.yaml:7:", "fps"},
      {"bad metric name", Minimal("criteria:\n  - {metric: Tip-Error, max: 3}\n"),
       "bad.yaml:7:", "Tip-Error"},
      {"criterion without bound", Minimal("criteria:\n  - {metric: tip_error_mm_mean}\n"),
       "bad.yaml:7:", "criteria[0]"},
      {"bad expect", Minimal("expect: maybe\n"), "bad.yaml:6:", "expect"},
      {"wrong type bool",
       Minimal("criteria:\n  tip_error_mm_mean: {max: 3, optional: sometimes}\n"),
       "bad.yaml:7:", "optional"},
      {"half turn between keyframes",
       "name: a\nduration_s: 2\nmotion:\n  keyframes:\n    - {t: 0}\n"
       "    - {t: 1, rotation_deg: [0, 180, 0]}\n",
       "bad.yaml:6:", "rotation_deg"},
      {"occluder without a path", Minimal("scene:\n  occluders:\n    - {shape: sphere}\n"),
       "bad.yaml:8:", "position_mm, path, keyframes"},
      {"unknown fault kind", Minimal("faults:\n  - {kind: fire, frame: 3}\n"),
       "bad.yaml:7:", "faults[0].kind"},
      {"fault key of another kind",
       Minimal("faults:\n  - {kind: zero_frame, frame: 3, fraction: 0.5}\n"),
       "bad.yaml:7:", "fraction"},
      {"unknown fault key", Minimal("faults:\n  - {kind: drop, frame: 3, colour: 1}\n"),
       "bad.yaml:7:", "colour"},
      {"fault after the last frame", Minimal("faults:\n  - {kind: drop, frames: [10, 60]}\n"),
       "bad.yaml:7:", "faults[0].frames"},
      {"fault frames backwards", Minimal("faults:\n  - {kind: drop, frames: [10, 5]}\n"),
       "bad.yaml:7:", "faults[0].frames"},
      {"fault without frames", Minimal("faults:\n  - {kind: zero_frame}\n"),
       "bad.yaml:7:", "frame, frames"},
      {"fault with frame and frames",
       Minimal("faults:\n  - {kind: zero_frame, frame: 1, frames: [1, 2]}\n"),
       "bad.yaml:7:", "frame, frames"},
      {"teleport over a range",
       Minimal("faults:\n  - {kind: teleport, frames: [1, 2], offset_mm: [1, 0, 0]}\n"),
       "bad.yaml:7:", "faults[0].frames"},
      {"teleport without an offset", Minimal("faults:\n  - {kind: teleport, frame: 1}\n"),
       "bad.yaml:7:", "offset_mm"},
      {"drop probability out of range",
       Minimal("faults:\n  - {kind: drop, frame: 1, probability: 1.5}\n"),
       "bad.yaml:7:", "probability"},
      {"wrong size of zero width", Minimal("faults:\n  - {kind: wrong_size, frame: 1, width: 0}\n"),
       "bad.yaml:7:", "width"},
      {"box with a radius",
       Minimal("scene:\n  occluders:\n    - {shape: box, radius_mm: 3, position_mm: [0, 0, 1]}\n"),
       "bad.yaml:8:", "radius_mm"},
  };
  for (const BadCase& bad : cases) {
    SCOPED_TRACE(bad.what);
    const std::string message = InputErrorMessage([&] { ParseScenario(bad.text, "bad.yaml"); });
    EXPECT_EQ(message.rfind(bad.location, 0), 0u) << message;
    EXPECT_THAT(message, HasSubstr(bad.key));
  }
}

TEST(ScenarioTest, FaultsParseWithDefaultsInFileOrder) {
  const Scenario scenario = ParseScenario(
      Minimal("faults:\n"
              "  - {kind: drop, frames: [5, 9]}\n"
              "  - {kind: invalid_pixels, frames: [10, 19], fraction: 0.25, block_px: 4}\n"
              "  - {kind: zero_frame, frame: 20}\n"
              "  - {kind: wrong_size, frame: 21, width: 640, height: 480}\n"
              "  - {kind: teleport, frame: 30, offset_mm: [90, -10, 5]}\n"),
      "faults.yaml");
  ASSERT_EQ(scenario.faults.size(), 5u);
  const std::vector<Fault>& f = scenario.faults;
  EXPECT_EQ(f[0].kind, FaultKind::kDrop);
  EXPECT_EQ(f[0].first_frame, 5);
  EXPECT_EQ(f[0].last_frame, 9);
  EXPECT_EQ(f[0].probability, 1.0);
  EXPECT_EQ(f[1].kind, FaultKind::kInvalidPixels);
  EXPECT_EQ(f[1].fraction, 0.25);
  EXPECT_EQ(f[1].block_px, 4);
  EXPECT_EQ(f[2].kind, FaultKind::kZeroFrame);
  EXPECT_EQ(f[2].first_frame, 20);
  EXPECT_EQ(f[2].last_frame, 20);
  EXPECT_EQ(f[3].width, 640);
  EXPECT_EQ(f[3].height, 480);
  EXPECT_EQ(f[4].kind, FaultKind::kTeleport);
  EXPECT_EQ(f[4].offset_mm, Eigen::Vector3d(90, -10, 5));
  for (size_t i = 0; i < f.size(); ++i) EXPECT_EQ(f[i].index, static_cast<int>(i));
  EXPECT_TRUE(ParseScenario(Minimal(), "none.yaml").faults.empty());
}

TEST(ScenarioTest, MissingFileAndRelativePaths) {
  EXPECT_THAT(InputErrorMessage([] { LoadScenario("/no/such/scenario.yaml"); }),
              HasSubstr("/no/such/scenario.yaml"));
  // Paths resolve against the scenario's folder, not the working directory.
  const std::string text = Minimal("hand: {mesh: ../../meshes/hand_left.glb, side: left}\n");
  EXPECT_NO_THROW(ParseScenario(text, kExamples + "inline.yaml"));
  EXPECT_THAT(InputErrorMessage([&] { ParseScenario(text, "/tmp/elsewhere/inline.yaml"); }),
              HasSubstr("/tmp/elsewhere/inline.yaml:6: hand.mesh"));
}

}  // namespace
}  // namespace handloop::sim

// The `motion` section of scenario files (sim/scenario.h), and the time windows that
// generators and occluder paths share.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>

#include "sim/internal/number_text.h"
#include "sim/internal/scenario_fields.h"

namespace handloop::sim::internal {
namespace {

std::vector<int> ParseDofs(const YamlField& field) {
  std::set<int> dofs;
  for (const YamlField& item : field.Items()) {
    const std::string name = item.Text();
    if (auto dof = FindDof(name)) {
      dofs.insert(*dof);
      continue;
    }
    const std::set<std::string> fingers = {"thumb", "index", "middle", "ring", "pinky"};
    bool group = false;
    for (int dof = 0; dof < kNumDofs; ++dof) {
      const DofInfo& info = GetDofInfo(dof);
      const std::string dof_name(info.name);
      const bool joint = dof >= kNumGlobalDofs;
      if ((name == "fingers" && joint) ||
          (fingers.count(name) && dof_name.rfind(name + "_", 0) == 0) ||
          (name == "flexion" && info.kind == DofKind::kFlexion) ||
          (name == "abduction" && info.kind == DofKind::kAbduction) ||
          (name == "position" && info.kind == DofKind::kTranslation) ||
          (name == "rotation" && info.kind == DofKind::kGlobalRotation)) {
        dofs.insert(dof);
        group = true;
      }
    }
    if (!group) {
      item.Fail("unknown DOF or group '" + name +
                "' (groups: fingers, thumb, index, middle, ring, pinky, flexion, abduction, "
                "position, rotation; DOFs as in sim/hand_pose.h, e.g. index_mcp_flex)");
    }
  }
  if (dofs.empty()) field.Fail("needs at least one DOF");
  return {dofs.begin(), dofs.end()};
}

std::vector<Keyframe> ParseKeyframes(const YamlField& field, const ScenarioContext& context) {
  std::vector<Keyframe> keyframes;
  HandPose pose = NamedPoseOrThrow("open");
  pose.dofs[2] = 400.0;  // in front of a camera at the world origin
  for (const YamlField& item : field.Items()) {
    item.ExpectMap({"t", "pose", "dofs", "position_mm", "rotation_deg"});
    Keyframe keyframe;
    keyframe.where = Where(item);
    const YamlField t = item.Required("t");
    keyframe.time_s = t.Number(0.0, context.duration_s);
    if (!keyframes.empty() && !(keyframe.time_s > keyframes.back().time_s)) {
      t.Fail("keyframe times must increase (" + t.Text() + " after " +
             internal::FormatNumber(keyframes.back().time_s) + ")");
    }
    if (auto name = item.Get("pose")) {
      HandPose named;
      AtField(*name, [&] { named = NamedPoseOrThrow(name->Text()); });
      std::copy(named.dofs.begin() + kNumGlobalDofs, named.dofs.end(),
                pose.dofs.begin() + kNumGlobalDofs);
    }
    if (auto dofs = item.Get("dofs")) {
      for (const auto& [key, value] : dofs->Entries()) {
        const auto dof = FindDof(key);
        if (dof && *dof < kNumGlobalDofs) value.Fail("use position_mm and rotation_deg");
        const std::string text = value.Text();
        AtField(value, [&, &key = key] { SetDofFromText(key, text, &pose); });
      }
    }
    if (auto v = item.Get("position_mm")) {
      const Eigen::Vector3d position = v->Vector3(kMaxLengthMm);
      for (int i = 0; i < 3; ++i) pose.dofs[i] = position[i];
    }
    const Eigen::Matrix3d previous = pose.GlobalTransform().linear();
    if (auto v = item.Get("rotation_deg")) {
      const Eigen::Vector3d rotation = v->Vector3(3600.0) * kDeg;
      for (int i = 0; i < 3; ++i) pose.dofs[3 + i] = rotation[i];
      // Between keyframes the shortest turn is taken: at 180 degrees there is none.
      const double turn =
          Eigen::AngleAxisd(previous.transpose() * pose.GlobalTransform().linear()).angle();
      if (!keyframes.empty() && turn > 179.0 * kDeg) {
        v->Fail("turns " + internal::FormatNumber(std::round(turn / kDeg * 1e3) / 1e3) +
                " degrees from the previous keyframe (at most 179; use rotate for spins)");
      }
    }
    keyframe.pose = pose;
    keyframes.push_back(keyframe);
  }
  if (keyframes.empty()) field.Fail("needs at least one keyframe");
  return keyframes;
}

}  // namespace

void ParseWindow(const YamlField& field, const ScenarioContext& context, double* start_s,
                 double* end_s, double* ramp_s) {
  *start_s = 0.0;
  *end_s = context.duration_s;
  if (auto value = field.Get("start_s")) *start_s = value->Number(0.0, context.duration_s);
  if (auto value = field.Get("end_s")) {
    *end_s = value->Number(0.0, kMaxTimeS);
    if (!(*end_s > *start_s)) value->Fail("end_s must be after start_s");
  }
  if (ramp_s == nullptr) return;
  *ramp_s = std::min(*ramp_s, 0.5 * (*end_s - *start_s));
  if (auto value = field.Get("ramp_s")) *ramp_s = value->Number(0.0, 0.5 * (*end_s - *start_s));
}

void ParseMotion(const YamlField& field, const ScenarioContext& context, ScenarioMotion* motion) {
  field.ExpectMap({"keyframes", "oscillate", "random_walk", "rotate", "leave_view"});
  motion->keyframes = ParseKeyframes(field.Required("keyframes"), context);
  if (auto list = field.Get("oscillate")) {
    for (const YamlField& item : ListOrOne(*list)) {
      item.ExpectMap({"dofs", "amplitude_deg", "amplitude_mm", "frequency_hz", "phase_deg",
                      "start_s", "end_s", "ramp_s"});
      Oscillation osc;
      osc.dofs = ParseDofs(item.Required("dofs"));
      const bool angles =
          std::any_of(osc.dofs.begin(), osc.dofs.end(), [](int d) { return d >= 3; });
      const bool lengths = osc.dofs.front() < 3;
      if (angles) osc.amplitude_rad = item.Required("amplitude_deg").Number(0.0, 180.0) * kDeg;
      if (lengths) osc.amplitude_mm = item.Required("amplitude_mm").Number(0.0, 5000.0);
      osc.frequency_hz = item.Required("frequency_hz").PositiveNumber(100.0);
      if (auto v = item.Get("phase_deg")) osc.phase_rad = v->Number(-360.0, 360.0) * kDeg;
      ParseWindow(item, context, &osc.start_s, &osc.end_s, &osc.ramp_s);
      motion->oscillations.push_back(osc);
    }
  }
  if (auto list = field.Get("random_walk")) {
    for (const YamlField& item : ListOrOne(*list)) {
      item.ExpectMap(
          {"dofs", "sigma_deg", "sigma_mm", "correlation_s", "seed", "start_s", "end_s", "ramp_s"});
      RandomWalk walk;
      walk.seed = context.seed;
      walk.dofs = ParseDofs(item.Required("dofs"));
      const bool angles =
          std::any_of(walk.dofs.begin(), walk.dofs.end(), [](int d) { return d >= 3; });
      if (angles) walk.sigma_rad = item.Required("sigma_deg").Number(0.0, 90.0) * kDeg;
      if (walk.dofs.front() < 3) walk.sigma_mm = item.Required("sigma_mm").Number(0.0, 2000.0);
      if (auto v = item.Get("correlation_s")) walk.correlation_s = v->Number(0.01, 100.0);
      if (auto v = item.Get("seed")) walk.seed = v->Uint64();
      ParseWindow(item, context, &walk.start_s, &walk.end_s, &walk.ramp_s);
      motion->random_walks.push_back(walk);
    }
  }
  if (auto list = field.Get("rotate")) {
    for (const YamlField& item : ListOrOne(*list)) {
      item.ExpectMap({"axis", "deg_per_s", "start_s", "end_s", "ramp_s"});
      Rotation rotation;
      const YamlField axis = item.Required("axis");
      if (axis.IsScalar()) {
        const std::string name = axis.Choice({"x", "y", "z"});
        rotation.axis = Eigen::Vector3d::Unit(name[0] - 'x');
      } else {
        rotation.axis = axis.Direction();
      }
      rotation.rad_per_s = item.Required("deg_per_s").Number(-36000.0, 36000.0) * kDeg;
      ParseWindow(item, context, &rotation.start_s, &rotation.end_s, &rotation.ramp_s);
      motion->rotations.push_back(rotation);
    }
  }
  if (auto list = field.Get("leave_view")) {
    for (const YamlField& item : ListOrOne(*list)) {
      item.ExpectMap({"start_s", "duration_s", "transition_s", "direction", "distance_mm"});
      LeaveView leave;
      leave.start_s = item.Required("start_s").Number(0.0, context.duration_s);
      leave.duration_s = item.Required("duration_s").PositiveNumber(kMaxTimeS);
      leave.transition_s = std::min(leave.transition_s, 0.5 * leave.duration_s);
      if (auto v = item.Get("transition_s"))
        leave.transition_s = v->Number(0.0, 0.5 * leave.duration_s);
      if (auto v = item.Get("distance_mm")) leave.distance_mm = v->PositiveNumber(1e4);
      if (auto v = item.Get("direction")) {
        if (v->IsScalar()) {
          const std::string name = v->Choice({"left", "right", "up", "down", "away"});
          leave.direction = name == "left"    ? Eigen::Vector3d(-1, 0, 0)
                            : name == "right" ? Eigen::Vector3d(1, 0, 0)
                            : name == "up"    ? Eigen::Vector3d(0, -1, 0)
                            : name == "down"  ? Eigen::Vector3d(0, 1, 0)
                                              : Eigen::Vector3d(0, 0, 1);
        } else {
          leave.direction = v->Direction();
        }
      }
      motion->leave_views.push_back(leave);
    }
  }
}

}  // namespace handloop::sim::internal

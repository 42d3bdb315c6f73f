// Reads scenario files (sim/scenario.h); scenarios/README.md documents every key.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include "sim/internal/scenario_fields.h"
#include "sim/scenario.h"

namespace handloop::sim {
namespace {

using internal::AtField;
using internal::IsWord;
using internal::kDeg;
using internal::kMaxLengthMm;
using internal::kMaxTimeS;
using internal::ListOrOne;
using internal::ParseMotion;
using internal::ParseWindow;
using internal::ScenarioContext;
using internal::Where;
using internal::YamlField;

class Parser {
 public:
  explicit Parser(const std::string& source_name)
      : folder_(std::filesystem::path(source_name).parent_path()) {}

  Scenario Parse(const YamlField& root);

 private:
  std::filesystem::path Resolve(const std::string& path) const {
    const std::filesystem::path file(path);
    return file.is_absolute() || folder_.empty() ? file : folder_ / file;
  }

  void ParseHand(const YamlField& field, ScenarioHand* hand) const;
  void ParseCamera(const YamlField& field, ScenarioCamera* camera) const;
  void ParseSensor(const YamlField& field, ScenarioSensor* sensor) const;
  void ParseScene(const YamlField& field, Scenario* scenario) const;
  Occluder ParseOccluder(const YamlField& field) const;
  void ParseCriteria(const YamlField& field, std::vector<Criterion>* criteria) const;
  Criterion ParseCriterion(const YamlField& field, const std::string& metric,
                           const YamlField& metric_field) const;

  std::filesystem::path folder_;
  ScenarioContext context_;
};

Scenario Parser::Parse(const YamlField& root) {
  if (!root.IsMap()) root.Fail("a scenario must be a YAML map of keys");
  root.ExpectMap({"name", "description", "seed", "fps", "duration_s", "hand", "camera", "sensor",
                  "scene", "motion", "tracker", "criteria", "faults", "expect"});
  Scenario scenario;
  scenario.source = {root.file(), 0};
  const YamlField name = root.Required("name");
  scenario.name = name.Text();
  if (!IsWord(scenario.name, false)) name.Fail("'" + scenario.name + "' is not of [a-z0-9_]+");
  if (auto field = root.Get("description")) scenario.description = field->Text();
  if (auto field = root.Get("seed")) scenario.seed = field->Uint64();
  context_.seed = scenario.seed;
  if (auto field = root.Get("fps")) scenario.fps = field->PositiveNumber(1000.0);
  scenario.duration_s = root.Required("duration_s").PositiveNumber(kMaxTimeS);
  context_.duration_s = scenario.duration_s;

  if (auto field = root.Get("hand")) ParseHand(*field, &scenario.hand);
  if (auto field = root.Get("camera")) ParseCamera(*field, &scenario.camera);
  if (auto field = root.Get("sensor")) {
    ParseSensor(*field, &scenario.sensor);
  } else {
    scenario.sensor.profile = LoadSensorProfile("senz3d");
  }
  if (auto field = root.Get("scene")) ParseScene(*field, &scenario);
  ParseMotion(root.Required("motion"), context_, &scenario.motion);
  if (auto field = root.Get("tracker")) {
    for (const auto& [key, value] : field->Entries()) {
      if (!IsWord(key, true)) value.Fail("tracker keys are of [a-z0-9_.]+");
      scenario.tracker[key] = value.Text();
      scenario.tracker_lines[key] = Where(value);
    }
  }
  if (auto field = root.Get("criteria")) ParseCriteria(*field, &scenario.criteria);
  if (auto field = root.Get("faults")) {
    internal::ParseFaults(*field, scenario.FrameCount(), &scenario.faults);
  }
  if (auto field = root.Get("expect"))
    scenario.expect_pass = field->Choice({"pass", "fail"}) == "pass";
  return scenario;
}

void Parser::ParseHand(const YamlField& field, ScenarioHand* hand) const {
  field.ExpectMap({"mesh", "side", "shape"});
  if (auto mesh = field.Get("mesh"); mesh && mesh->Text() != "default") {
    hand->mesh_file = Resolve(mesh->Text());
    std::error_code error;
    if (!std::filesystem::is_regular_file(hand->mesh_file, error)) {
      mesh->Fail("mesh file '" + hand->mesh_file.string() + "' does not exist");
    }
  }
  if (auto side = field.Get("side")) {
    hand->side = side->Choice({"right", "left"}) == "left" ? Side::kLeft : Side::kRight;
  }
  if (auto shape = field.Get("shape")) {
    if (!hand->mesh_file.empty()) shape->Fail("applies to the generated mesh only (mesh: default)");
    internal::ParseHandShape(*shape, &hand->shape, &hand->shape_keys);
  }
}

void Parser::ParseCamera(const YamlField& field, ScenarioCamera* camera) const {
  field.ExpectMap({"intrinsics", "path"});
  if (auto intrinsics = field.Get("intrinsics")) {
    internal::ParseIntrinsics(*intrinsics, &camera->intrinsics, &camera->intrinsics_name);
  }
  const auto path = field.Get("path");
  if (!path) return;
  if (path->IsScalar()) {
    path->Choice({"static"});
    return;
  }
  path->ExpectMap({"type", "position_mm", "rotation_deg", "step_frequency_hz", "bob_amplitude_mm",
                   "sway_amplitude_mm", "nod_amplitude_deg", "yaw_drift_deg",
                   "yaw_drift_correlation_s", "seed"});
  const bool egocentric = path->Required("type").Choice({"static", "egocentric"}) == "egocentric";
  if (auto v = path->Get("position_mm")) camera->placement.position_mm = v->Vector3(kMaxLengthMm);
  if (auto v = path->Get("rotation_deg")) camera->placement.rotation_rad = v->Vector3(3600) * kDeg;
  if (!egocentric) {
    for (const auto& [key, value] : path->Entries()) {
      if (key != "type" && key != "position_mm" && key != "rotation_deg") {
        value.Fail("only for type: egocentric");
      }
    }
    return;
  }
  EgocentricPath& ego = camera->egocentric.emplace();
  ego.seed = context_.seed;
  if (auto v = path->Get("step_frequency_hz")) ego.step_frequency_hz = v->Number(0.0, 10.0);
  if (auto v = path->Get("bob_amplitude_mm")) ego.bob_amplitude_mm = v->Number(0.0, 500.0);
  if (auto v = path->Get("sway_amplitude_mm")) ego.sway_amplitude_mm = v->Number(0.0, 500.0);
  if (auto v = path->Get("nod_amplitude_deg")) ego.nod_amplitude_rad = v->Number(0.0, 45.0) * kDeg;
  if (auto v = path->Get("yaw_drift_deg")) ego.yaw_drift_rad = v->Number(0.0, 90.0) * kDeg;
  if (auto v = path->Get("yaw_drift_correlation_s")) {
    ego.yaw_drift_correlation_s = v->Number(0.05, 100.0);
  }
  if (auto v = path->Get("seed")) ego.seed = v->Uint64();
}

void Parser::ParseSensor(const YamlField& field, ScenarioSensor* sensor) const {
  sensor->profile = internal::ParseSensorProfile(field, folder_);
}

void Parser::ParseScene(const YamlField& field, Scenario* scenario) const {
  field.ExpectMap({"planes", "occluders"});
  if (auto planes = field.Get("planes")) {
    for (const YamlField& item : ListOrOne(*planes)) {
      item.ExpectMap({"point_mm", "distance_mm", "normal"});
      BackgroundPlane plane;
      if (auto normal = item.Get("normal")) plane.normal = normal->Direction();
      const auto point = item.Get("point_mm");
      const auto distance = item.Get("distance_mm");
      if (point && distance) item.Fail("give point_mm or distance_mm, not both");
      if (!point && !distance) item.Fail("needs point_mm or distance_mm");
      plane.point_mm = point ? point->Vector3(kMaxLengthMm)
                             : Eigen::Vector3d(-distance->Number(0.0, kMaxLengthMm) * plane.normal);
      scenario->planes.push_back(plane);
    }
  }
  if (auto occluders = field.Get("occluders")) {
    for (const YamlField& item : ListOrOne(*occluders)) {
      scenario->occluders.push_back(ParseOccluder(item));
    }
    if (scenario->occluders.size() > 200) occluders->Fail("at most 200 occluders");
  }
}

Occluder Parser::ParseOccluder(const YamlField& field) const {
  field.ExpectMap({"shape", "radius_mm", "size_mm", "length_mm", "rotation_deg", "position_mm",
                   "path", "keyframes"});
  Occluder occluder;
  const std::string shape = field.Required("shape").Choice({"sphere", "box", "capsule"});
  occluder.type = shape == "sphere" ? Primitive::Type::kSphere
                  : shape == "box"  ? Primitive::Type::kBox
                                    : Primitive::Type::kCapsule;
  const bool box = occluder.type == Primitive::Type::kBox;
  const bool capsule = occluder.type == Primitive::Type::kCapsule;
  for (const auto& [key, value] : field.Entries()) {
    if ((key == "radius_mm" && box) || (key == "size_mm" && !box) ||
        (key == "length_mm" && !capsule) || (key == "rotation_deg" && !box && !capsule)) {
      value.Fail("does not apply to a " + shape);
    }
  }
  if (auto v = field.Get("radius_mm")) occluder.radius_mm = v->PositiveNumber(5000.0);
  if (auto v = field.Get("length_mm")) occluder.length_mm = v->PositiveNumber(5000.0);
  if (auto v = field.Get("rotation_deg")) occluder.rotation_rad = v->Vector3(3600.0) * kDeg;
  if (auto v = field.Get("size_mm")) {
    occluder.size_mm = v->Vector3(1e4);
    if (!(occluder.size_mm.minCoeff() > 0.0)) v->Fail("sizes must be greater than 0");
  }
  const auto position = field.Get("position_mm");
  const auto path = field.Get("path");
  const auto keyframes = field.Get("keyframes");
  if ((position ? 1 : 0) + (path ? 1 : 0) + (keyframes ? 1 : 0) != 1) {
    field.Fail("needs exactly one of position_mm, path, keyframes");
  }
  if (position) {
    occluder.times_s = {0.0};
    occluder.positions_mm = {position->Vector3(kMaxLengthMm)};
  } else if (path) {
    path->ExpectMap({"from_mm", "to_mm", "start_s", "end_s", "ease"});
    double start_s = 0.0, end_s = 0.0;
    ParseWindow(*path, context_, &start_s, &end_s, nullptr);
    occluder.times_s = {start_s, end_s};
    occluder.positions_mm = {path->Required("from_mm").Vector3(kMaxLengthMm),
                             path->Required("to_mm").Vector3(kMaxLengthMm)};
    if (auto ease = path->Get("ease"))
      occluder.linear = ease->Choice({"linear", "smooth"}) == "linear";
  } else {
    occluder.linear = false;
    for (const YamlField& item : keyframes->Items()) {
      item.ExpectMap({"t", "position_mm"});
      const YamlField t = item.Required("t");
      const double time_s = t.Number(0.0, context_.duration_s);
      if (!occluder.times_s.empty() && !(time_s > occluder.times_s.back())) {
        t.Fail("keyframe times must increase (" + t.Text() + " after an earlier keyframe)");
      }
      occluder.times_s.push_back(time_s);
      occluder.positions_mm.push_back(item.Required("position_mm").Vector3(kMaxLengthMm));
    }
    if (occluder.times_s.empty()) keyframes->Fail("needs at least one keyframe");
  }
  return occluder;
}

Criterion Parser::ParseCriterion(const YamlField& field, const std::string& metric,
                                 const YamlField& metric_field) const {
  Criterion criterion;
  criterion.metric = metric;
  criterion.where = Where(metric_field);
  if (!IsWord(metric, true)) metric_field.Fail("metric '" + metric + "' is not of [a-z0-9_.]+");
  if (auto v = field.Get("min")) criterion.min = v->Number(-1e300, 1e300);
  if (auto v = field.Get("max")) criterion.max = v->Number(-1e300, 1e300);
  if (auto v = field.Get("optional")) criterion.optional = v->Bool();
  if (!criterion.min && !criterion.max) field.Fail("needs min, max or both");
  if (criterion.min && criterion.max && *criterion.min > *criterion.max) {
    field.Fail("min is greater than max");
  }
  return criterion;
}

void Parser::ParseCriteria(const YamlField& field, std::vector<Criterion>* criteria) const {
  if (field.IsMap()) {
    // metric: {min, max, optional}
    for (const auto& [metric, value] : field.Entries()) {
      value.ExpectMap({"min", "max", "optional"});
      criteria->push_back(ParseCriterion(value, metric, value));
    }
    return;
  }
  for (const YamlField& item : field.Items()) {
    item.ExpectMap({"metric", "min", "max", "optional"});
    const YamlField metric = item.Required("metric");
    criteria->push_back(ParseCriterion(item, metric.Text(), metric));
  }
}

}  // namespace

int Scenario::FrameCount() const {
  // The tolerance keeps 2 s at 60 fps at 120 frames despite rounding.
  return static_cast<int>(std::ceil(duration_s * fps - 1e-9));
}

Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name) {
  return Parser(source_name).Parse(YamlField::Parse(yaml_text, source_name));
}

Scenario LoadScenario(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError("cannot read scenario file '" + path.string() + "'");
  const std::string text(std::istreambuf_iterator<char>(file), {});
  if (file.bad()) throw InputError("cannot read scenario file '" + path.string() + "'");
  return ParseScenario(text, path.string());
}

namespace internal {

void ParseHandShape(const YamlField& field, HandShape* shape, std::vector<std::string>* keys) {
  for (const auto& [key, value] : field.Entries()) {
    const std::string text = value.Text();
    AtField(value, [&, &key = key] { SetShapeKey(key, text, shape); });
    keys->push_back(key + "=" + text);
  }
}

void ParseIntrinsics(const YamlField& field, CameraIntrinsics* intrinsics, std::string* name) {
  if (field.IsScalar()) {
    field.Choice({"senz3d"});
    return;
  }
  // Keys not given keep the Senz3D value.
  field.ExpectMap({"width", "height", "fx", "fy", "cx", "cy"});
  CameraIntrinsics& k = *intrinsics;
  *name = "custom";
  if (auto v = field.Get("width")) k.width = v->Integer(16, 4096);
  if (auto v = field.Get("height")) k.height = v->Integer(16, 4096);
  if (auto v = field.Get("fx")) k.fx = v->PositiveNumber(1e5);
  if (auto v = field.Get("fy")) k.fy = v->PositiveNumber(1e5);
  if (auto v = field.Get("cx")) k.cx = v->Number(0.0, k.width);
  if (auto v = field.Get("cy")) k.cy = v->Number(0.0, k.height);
  if (!(k.cx <= k.width && k.cy <= k.height)) field.Fail("cx, cy must lie in the image");
}

SensorProfile ParseSensorProfile(const YamlField& field, const std::filesystem::path& folder) {
  field.ExpectMap({"profile", "set"});
  std::string profile = "senz3d";
  const auto profile_field = field.Get("profile");
  if (profile_field) profile = profile_field->Text();
  const std::vector<std::string> built_in = BuiltInSensorProfiles();
  const std::filesystem::path file = std::filesystem::path(profile).is_absolute() || folder.empty()
                                         ? std::filesystem::path(profile)
                                         : folder / profile;
  if (std::find(built_in.begin(), built_in.end(), profile) == built_in.end() &&
      std::filesystem::is_regular_file(file)) {
    profile = file.string();
  }
  SensorProfile loaded;
  AtField(profile_field ? *profile_field : field, [&] { loaded = LoadSensorProfile(profile); });
  if (auto set = field.Get("set")) {
    for (const auto& [key, value] : set->Entries()) {
      const std::string text = value.Text();
      AtField(value, [&, &key = key] { SetSensorKey(key, text, &loaded); });
    }
  }
  return loaded;
}

}  // namespace internal

}  // namespace handloop::sim

// Pieces of the scenario parser (sim/scenario_parser.cc) shared by its files.
#ifndef HANDLOOP_SIM_INTERNAL_SCENARIO_FIELDS_H_
#define HANDLOOP_SIM_INTERNAL_SCENARIO_FIELDS_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/input_error.h"
#include "sim/internal/yaml_fields.h"
#include "sim/scenario.h"

namespace handloop::sim::internal {

inline constexpr double kDeg = M_PI / 180.0;
inline constexpr double kMaxTimeS = 1e5;
inline constexpr double kMaxLengthMm = 1e5;

inline bool IsWord(const std::string& text, bool allow_dot) {
  if (text.empty()) return false;
  return std::all_of(text.begin(), text.end(), [allow_dot](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || (allow_dot && c == '.');
  });
}

inline SourceLocation Where(const YamlField& field) { return {field.file(), field.line()}; }

// Runs a check of another module and puts the field's location in front of its message.
template <typename F>
void AtField(const YamlField& field, F&& call) {
  try {
    call();
  } catch (const InputError& error) {
    field.Fail(error.what());
  }
}

// A list, or one map standing for a list of one.
inline std::vector<YamlField> ListOrOne(const YamlField& field) {
  if (field.IsMap()) return {field};
  return field.Items();
}

// What parts of the file need from the top level.
struct ScenarioContext {
  std::uint64_t seed = 1;
  double duration_s = 0.0;
};

// start_s (default 0), end_s (default the scenario's end) and, when ramp_s is given,
// the ramp (its value on entry is the default, shortened to half the window).
void ParseWindow(const YamlField& field, const ScenarioContext& context, double* start_s,
                 double* end_s, double* ramp_s);

// hand.shape: each KEY: VALUE through SetShapeKey, recorded as KEY=VALUE in keys.
void ParseHandShape(const YamlField& field, HandShape* shape, std::vector<std::string>* keys);

// camera.intrinsics: `senz3d`, or a map whose keys override the Senz3D's (name becomes
// "custom").
void ParseIntrinsics(const YamlField& field, CameraIntrinsics* intrinsics, std::string* name);

// sensor: {profile: NAME or FILE (relative to folder), set: {KEY: VALUE}}.
SensorProfile ParseSensorProfile(const YamlField& field, const std::filesystem::path& folder);

// The `motion` map.
void ParseMotion(const YamlField& field, const ScenarioContext& context, ScenarioMotion* motion);

// The `faults` list (or one map); frames must lie in [0, frame_count).
void ParseFaults(const YamlField& field, int frame_count, std::vector<Fault>* faults);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_SCENARIO_FIELDS_H_

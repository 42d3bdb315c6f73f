#include "sim/sensor_parameters.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "sim/input_error.h"
#include "sim/internal/number_text.h"
#include "sim/internal/sensor_profile_data.h"

namespace handloop::sim {
namespace {

using internal::FormatNumber;

// A key reads and writes its field through the accessor of the field's kind.
struct SensorKey {
  std::string_view name;
  double min;
  double max;
  std::string_view meaning;
  double SensorParameters::*real_field;
  int SensorParameters::*integer_field;
  bool SensorParameters::*codes_field;  // text "zero" or "depthsense"
};

constexpr SensorKey Real(std::string_view name, double min, double max,
                         double SensorParameters::*field, std::string_view meaning) {
  return {name, min, max, meaning, field, nullptr, nullptr};
}
constexpr SensorKey Integer(std::string_view name, double min, double max,
                            int SensorParameters::*field, std::string_view meaning) {
  return {name, min, max, meaning, nullptr, field, nullptr};
}

using P = SensorParameters;
const std::array<SensorKey, 22> kSensorKeys = {{
    Integer("supersample", 1, 8, &P::supersample, "n: n x n sub-rays per edge pixel"),
    Real("footprint_px", 0.5, 2.0, &P::footprint_px, "side of the square pixel footprint"),
    Real("edge_depth_step_mm", 1, 1000, &P::edge_depth_step_mm,
         "neighbour depth difference that marks an edge pixel"),
    Real("modulation_mhz", 1, 500, &P::modulation_mhz, "modulation frequency (phase per mm)"),
    Real("albedo_hand", 0.01, 1, &P::albedo_hand, "near-infrared albedo of the hand"),
    Real("albedo_background", 0.01, 1, &P::albedo_background, "albedo of background planes"),
    Real("albedo_occluder", 0.01, 1, &P::albedo_occluder, "albedo of occluding objects"),
    Real("min_amplitude", 0, 10, &P::min_amplitude, "confidence threshold on measured amplitude"),
    Real("amplitude_noise", 0, 1, &P::amplitude_noise, "sigma of the amplitude noise"),
    Real("depth_noise_mm_at_300mm", 0, 50, &P::depth_noise_mm_at_300mm,
         "axial noise sigma at amplitude 1 (frontal albedo 1 at 300 mm)"),
    Real("saturation_mm", 0, 1000, &P::saturation_mm, "nearer depths saturate (0 = never)"),
    Real("far_limit_mm", 100, 65535, &P::far_limit_mm, "farther depths are out of range"),
    Integer("quantization_mm", 1, 100, &P::quantization_mm, "depth step of the output"),
    {"invalid_codes", 0, 1, "zero, or depthsense (32001 low confidence, 32002 saturated)", nullptr,
     nullptr, &P::depthsense_codes},
    Real("fixed_pattern_mm", 0, 50, &P::fixed_pattern_mm, "sigma of a fixed per-pixel offset"),
    Real("edge_jitter_px", 0, 2, &P::edge_jitter_px, "sigma of per-frame edge footprint shifts"),
    Real("exposure_ms", 0, 100, &P::exposure_ms, "exposure time for motion blur"),
    Integer("exposure_samples", 1, 16, &P::exposure_samples,
            "instants sampled in the exposure (1 = no motion blur)"),
    Real("timestamp_jitter_ms", 0, 100, &P::timestamp_jitter_ms, "sigma of the timestamp's error"),
    Real("frame_drop_probability", 0, 1, &P::frame_drop_probability,
         "chance that a frame delivers no image"),
    Real("invalid_burst_probability", 0, 1, &P::invalid_burst_probability,
         "chance per frame of a disc of invalid pixels"),
    Real("invalid_burst_radius_px", 1, 200, &P::invalid_burst_radius_px,
         "radius of an invalid burst"),
}};

std::string KeyName(std::string_view key) { return "sensor key '" + std::string(key) + "'"; }

const SensorKey& FindKey(std::string_view key) {
  const auto spec = std::find_if(kSensorKeys.begin(), kSensorKeys.end(),
                                 [key](const SensorKey& k) { return k.name == key; });
  if (spec == kSensorKeys.end()) {
    std::string valid;
    for (const SensorKey& k : kSensorKeys)
      valid += (valid.empty() ? "" : ", ") + std::string(k.name);
    throw InputError("unknown sensor key '" + std::string(key) + "' (valid: " + valid + ")");
  }
  return *spec;
}

std::string ValueText(const SensorKey& key, const SensorParameters& parameters) {
  if (key.real_field) return FormatNumber(parameters.*key.real_field);
  if (key.integer_field) return std::to_string(parameters.*key.integer_field);
  return parameters.*key.codes_field ? "depthsense" : "zero";
}

// A map key's text. A key that is a list or map (YAML's `? [a]: 1`, found by
// fuzz/sensor_profile_fuzzer.cc) made as<std::string>() throw yaml-cpp's
// TypedBadConversion, which named neither the file nor the line.
std::string KeyText(const YAML::Node& key, const std::string& where) {
  if (!key.IsScalar()) {
    throw InputError(where + ":" + std::to_string(key.Mark().line + 1) +
                     ": keys must be plain words");
  }
  return key.Scalar();
}

// Applies the `parameters` map of a profile document; `where` names the document.
void ApplyParameters(const YAML::Node& map, const std::string& where, SensorParameters* parameters,
                     std::set<std::string>* seen) {
  if (!map.IsMap()) {
    throw InputError(where + ":" + std::to_string(map.Mark().line + 1) +
                     ": 'parameters' must be a map of sensor keys");
  }
  for (const auto& entry : map) {
    const std::string key = KeyText(entry.first, where);
    const std::string line = where + ":" + std::to_string(entry.first.Mark().line + 1) + ": ";
    if (!entry.second.IsScalar()) throw InputError(line + KeyName(key) + " needs a single value");
    try {
      SetSensorKey(key, entry.second.Scalar(), parameters);
    } catch (const InputError& error) {
      throw InputError(line + error.what());
    }
    seen->insert(key);
  }
}

struct ProfileDocument {
  std::string name;
  std::string base;
  SensorParameters parameters;
  std::set<std::string> keys;
};

ProfileDocument ParseProfile(const std::string& text, const std::string& where,
                             const SensorParameters& start) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw InputError(where + ":" + std::to_string(error.mark.line + 1) + ": " + error.msg);
  }
  if (!root.IsMap()) throw InputError(where + ": a sensor profile must be a YAML map");
  ProfileDocument document;
  document.parameters = start;
  for (const auto& entry : root) {
    const std::string key = KeyText(entry.first, where);
    const std::string line = where + ":" + std::to_string(entry.first.Mark().line + 1) + ": ";
    if (key == "parameters") continue;
    if (key != "name" && key != "description" && key != "base") {
      throw InputError(line + "unknown profile key '" + key +
                       "' (valid: name, description, base, parameters)");
    }
    if (!entry.second.IsScalar()) throw InputError(line + "'" + key + "' needs a single value");
    if (key == "name") document.name = entry.second.Scalar();
    if (key == "base") document.base = entry.second.Scalar();
  }
  if (root["parameters"]) {
    ApplyParameters(root["parameters"], where, &document.parameters, &document.keys);
  }
  return document;
}

const internal::SensorProfileData* FindBuiltIn(const std::string& name) {
  for (const internal::SensorProfileData& data : internal::BuiltInSensorProfileData()) {
    if (data.name == name) return &data;
  }
  return nullptr;
}

SensorProfile LoadBuiltIn(const internal::SensorProfileData& data) {
  const std::string where = "built-in sensor profile '" + std::string(data.name) + "'";
  ProfileDocument document = ParseProfile(std::string(data.yaml), where, SensorParameters());
  // A built-in profile documents every key, so none silently takes the ideal value.
  for (const SensorKey& key : kSensorKeys) {
    if (!document.keys.count(std::string(key.name))) {
      throw std::logic_error(where + " does not set " + KeyName(key.name));
    }
  }
  ValidateSensorParameters(document.parameters);
  return {std::string(data.name), {}, document.parameters};
}

}  // namespace

bool SensorParameters::operator==(const SensorParameters& other) const {
  for (const SensorKey& key : kSensorKeys) {
    if (ValueText(key, *this) != ValueText(key, other)) return false;
  }
  return true;
}

std::vector<std::string> BuiltInSensorProfiles() {
  std::vector<std::string> names;
  for (const internal::SensorProfileData& data : internal::BuiltInSensorProfileData()) {
    names.emplace_back(data.name);
  }
  return names;
}

SensorProfile LoadSensorProfile(const std::string& name_or_file) {
  if (const internal::SensorProfileData* data = FindBuiltIn(name_or_file)) {
    return LoadBuiltIn(*data);
  }
  std::string names;
  for (const std::string& name : BuiltInSensorProfiles())
    names += (names.empty() ? "" : ", ") + name;
  std::error_code error;
  if (!std::filesystem::is_regular_file(name_or_file, error)) {
    throw InputError("unknown sensor profile '" + name_or_file + "' (built-in: " + names +
                     "; or the path of a profile YAML file)");
  }
  std::string text;
  {
    std::ifstream file(name_or_file, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
    if (!file && !file.eof()) throw InputError("cannot read sensor profile '" + name_or_file + "'");
  }
  // The base comes first, then this file's keys on top of it.
  ProfileDocument header = ParseProfile(text, name_or_file, SensorParameters());
  const std::string base = header.base.empty() ? "senz3d" : header.base;
  const internal::SensorProfileData* base_data = FindBuiltIn(base);
  if (base_data == nullptr) {
    throw InputError(name_or_file + ": unknown base profile '" + base + "' (built-in: " + names +
                     ")");
  }
  ProfileDocument document = ParseProfile(text, name_or_file, LoadBuiltIn(*base_data).parameters);
  ValidateSensorParameters(document.parameters);
  return {name_or_file, {}, document.parameters};
}

void SetSensorKey(std::string_view key, std::string_view value, SensorParameters* parameters) {
  const SensorKey& spec = FindKey(key);
  if (spec.real_field) {
    parameters->*spec.real_field =
        internal::ParseNumberInRange<double>(KeyName(key), value, spec.min, spec.max);
  } else if (spec.integer_field) {
    parameters->*spec.integer_field =
        internal::ParseNumberInRange<int>(KeyName(key), value, spec.min, spec.max);
  } else if (value == "zero" || value == "depthsense") {
    parameters->*spec.codes_field = value == "depthsense";
  } else {
    throw InputError(KeyName(key) + ": value '" + std::string(value) +
                     "' is not one of zero, depthsense");
  }
}

void SetSensorKey(std::string_view key, std::string_view value, SensorProfile* profile) {
  SetSensorKey(key, value, &profile->parameters);
  profile->overrides.push_back(std::string(key) + "=" + std::string(value));
}

std::vector<std::pair<std::string, std::string>> SensorKeyValues(
    const SensorParameters& parameters) {
  std::vector<std::pair<std::string, std::string>> values;
  for (const SensorKey& key : kSensorKeys) {
    values.emplace_back(std::string(key.name), ValueText(key, parameters));
  }
  return values;
}

std::string SensorProfileJson(const SensorProfile& profile) {
  nlohmann::json parameters = nlohmann::json::object();
  for (const SensorKey& key : kSensorKeys) {
    const std::string name(key.name);
    if (key.real_field) parameters[name] = profile.parameters.*key.real_field;
    if (key.integer_field) parameters[name] = profile.parameters.*key.integer_field;
    if (key.codes_field) parameters[name] = ValueText(key, profile.parameters);
  }
  return nlohmann::json{
      {"name", profile.name}, {"overrides", profile.overrides}, {"parameters", parameters}}
      .dump();
}

std::string SensorKeysHelp() {
  std::string help;
  for (const SensorKey& key : kSensorKeys) {
    std::string line = std::string(key.name);
    if (!key.codes_field) line += " [" + FormatNumber(key.min) + ", " + FormatNumber(key.max) + "]";
    line.resize(std::max<size_t>(line.size() + 1, 42), ' ');
    help += line + std::string(key.meaning) + "\n";
  }
  return help;
}

void ValidateSensorParameters(const SensorParameters& parameters) {
  for (const SensorKey& key : kSensorKeys) {
    if (key.codes_field) continue;
    const double value =
        key.real_field ? parameters.*key.real_field : parameters.*key.integer_field;
    if (!(value >= key.min && value <= key.max)) {
      throw InputError(
          internal::OutsideRangeMessage(KeyName(key.name), FormatNumber(value), key.min, key.max));
    }
  }
}

}  // namespace handloop::sim

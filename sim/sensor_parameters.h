// Parameters of the time-of-flight sensor model (sim/tof_sensor.h) and the named
// profiles that set them. sim/README.md explains every effect and where each default
// comes from.
//
// A default-constructed SensorParameters is the `ideal` sensor: no effect at all, the
// rendered depth rounded to millimetres. The built-in profiles `ideal`, `senz3d` (the
// default) and `senz3d_harsh` are YAML files (sim/sensor_profiles/) compiled into the
// library; a user's YAML profile starts from a built-in `base` and overrides keys.
#ifndef HANDLOOP_SIM_SENSOR_PARAMETERS_H_
#define HANDLOOP_SIM_SENSOR_PARAMETERS_H_

#include <string>
#include <string_view>
#include <vector>

namespace handloop::sim {

struct SensorParameters {
  // Pixel footprint and flying pixels. Pixels whose footprint may straddle a depth
  // edge are supersampled with supersample x supersample stratified sub-rays over a
  // square footprint of footprint_px pixels, mixed as time-of-flight phasors.
  int supersample = 1;               // n; 1 = one ray per pixel, no mixing
  double footprint_px = 1.0;         // side of the square footprint, pixels
  double edge_depth_step_mm = 10.0;  // a neighbour this much nearer or farther marks an edge
  double modulation_mhz = 50.0;      // sets the phase of a path length
  // Amplitude: albedo * cos(incidence) * (300 mm / range)^2, so 1 = a frontal
  // albedo-1 surface at 300 mm on the axis.
  double albedo_hand = 0.6;
  double albedo_background = 0.8;
  double albedo_occluder = 0.5;
  // Confidence: pixels whose measured amplitude (amplitude + Gaussian amplitude
  // noise) is below min_amplitude are dropped.
  double min_amplitude = 0.0;
  double amplitude_noise = 0.0;  // sigma of the amplitude noise
  // Axial noise: Gaussian in depth with sigma = depth_noise_mm_at_300mm / amplitude.
  double depth_noise_mm_at_300mm = 0.0;
  // Range: nearer than saturation_mm saturates, farther than far_limit_mm is out of
  // range (low confidence); 0 and above 65535 switch them off.
  double saturation_mm = 0.0;
  double far_limit_mm = 65535.0;
  int quantization_mm = 1;  // depth is rounded to multiples of this
  // Invalid pixels read 0, or with depthsense_codes the DepthSense SDK's codes:
  // 32001 low confidence (dropped, out of range), 32002 saturated.
  bool depthsense_codes = false;
  // Stress-test knobs, all off in the built-in profiles except senz3d_harsh.
  double fixed_pattern_mm = 0.0;           // sigma of a per-pixel offset constant over frames
  double edge_jitter_px = 0.0;             // sigma of a per-frame shift of edge footprints
  double exposure_ms = 0.0;                // motion blur: exposure time ...
  int exposure_samples = 1;                // ... sampled at this many instants (1 = none)
  double timestamp_jitter_ms = 0.0;        // sigma of the reported timestamp's error
  double frame_drop_probability = 0.0;     // a dropped frame delivers no image
  double invalid_burst_probability = 0.0;  // per frame: a disc of pixels reads invalid
  double invalid_burst_radius_px = 12.0;

  bool operator==(const SensorParameters& other) const;
  bool operator!=(const SensorParameters& other) const { return !(*this == other); }
};

// A named set of parameters: what every output records.
struct SensorProfile {
  std::string name;                    // built-in name, or the YAML file it came from
  std::vector<std::string> overrides;  // KEY=VALUE applied on top, in order
  SensorParameters parameters;
};

// Names of the built-in profiles, in a fixed order.
std::vector<std::string> BuiltInSensorProfiles();

// A built-in profile by name, or the profile in a YAML file when `name_or_file`
// names no built-in one (it then has to be an existing file). Throws InputError
// naming the profile or file, the line and the key on any problem.
SensorProfile LoadSensorProfile(const std::string& name_or_file);

// Sets one key from its text (as in `--sensor-set KEY=VALUE`), checking its type and
// range; throws InputError naming the key. Records the override in the profile.
void SetSensorKey(std::string_view key, std::string_view value, SensorProfile* profile);
// Same, on bare parameters.
void SetSensorKey(std::string_view key, std::string_view value, SensorParameters* parameters);

// Every key in a fixed order, with its text value: what `sim/README.md` documents
// and what outputs record.
std::vector<std::pair<std::string, std::string>> SensorKeyValues(
    const SensorParameters& parameters);

// The profile as a JSON object {"name", "overrides", "parameters": {key: value}}.
std::string SensorProfileJson(const SensorProfile& profile);

// One line per key: name, range, meaning.
std::string SensorKeysHelp();

// Throws InputError naming the first key outside its range.
void ValidateSensorParameters(const SensorParameters& parameters);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_SENSOR_PARAMETERS_H_

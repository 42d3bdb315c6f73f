#include "tracker/tracker_config.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace handloop::tracker {
namespace {

enum class KeyType { kReal, kInteger, kBoolean, kText };

// One key: where its value lives in a config, its type and range.
struct Key {
  const char* name = nullptr;
  KeyType type = KeyType::kReal;
  double lower = 0;
  double upper = 0;
  const char* meaning = nullptr;
  std::function<double*(TrackerConfig&)> real;
  std::function<int*(TrackerConfig&)> integer;
  std::function<bool*(TrackerConfig&)> boolean;
  std::function<std::uint64_t*(TrackerConfig&)> seed;
  // kText: the value as text, and its setter (throws std::invalid_argument with the
  // problem for a value it refuses).
  std::function<std::string(const TrackerConfig&)> get_text;
  std::function<void(TrackerConfig&, const std::string&)> set_text;
  const char* range_text = nullptr;
};

Key Base(const char* name, KeyType type, double lower, double upper, const char* meaning) {
  Key key;
  key.name = name;
  key.type = type;
  key.lower = lower;
  key.upper = upper;
  key.meaning = meaning;
  return key;
}

Key Real(const char* name, double lower, double upper, const char* meaning,
         std::function<double*(TrackerConfig&)> field) {
  Key key = Base(name, KeyType::kReal, lower, upper, meaning);
  key.real = std::move(field);
  return key;
}
Key Integer(const char* name, double lower, double upper, const char* meaning,
            std::function<int*(TrackerConfig&)> field) {
  Key key = Base(name, KeyType::kInteger, lower, upper, meaning);
  key.integer = std::move(field);
  return key;
}
Key Boolean(const char* name, const char* meaning, std::function<bool*(TrackerConfig&)> field) {
  Key key = Base(name, KeyType::kBoolean, 0, 1, meaning);
  key.boolean = std::move(field);
  return key;
}
Key Text(const char* name, const char* range, const char* meaning,
         std::function<std::string(const TrackerConfig&)> get,
         std::function<void(TrackerConfig&, const std::string&)> set) {
  Key key = Base(name, KeyType::kText, 0, 0, meaning);
  key.get_text = std::move(get);
  key.set_text = std::move(set);
  key.range_text = range;
  return key;
}

TrackerMode ParseMode(const std::string& text) {
  if (text == "depth_only") return TrackerMode::kDepthOnly;
  if (text == "late_fusion") return TrackerMode::kLateFusion;
  throw std::invalid_argument("is not depth_only or late_fusion");
}

constexpr double kHuge = 1e9;

const std::vector<Key>& Keys() {
  static const std::vector<Key> keys = [] {
    std::vector<Key> k;
    using C = TrackerConfig;
    k.push_back(Real("hand_length_scale", 0.3, 3, "hand model length scale before any fit",
                     [](C& c) { return &c.hand_scales.length; }));
    k.push_back(Real("hand_width_scale", 0.3, 3, "hand model width scale before any fit",
                     [](C& c) { return &c.hand_scales.width; }));
    k.push_back(Real("hand_sigma_scale", 0.3, 3, "hand model Gaussian sigma scale before any fit",
                     [](C& c) { return &c.hand_scales.sigma; }));
    k.push_back(Real("near_mm", 1, 32000, "working volume near limit",
                     [](C& c) { return &c.depth.near_mm; }));
    k.push_back(
        Real("far_mm", 1, 32000, "working volume far limit", [](C& c) { return &c.depth.far_mm; }));
    k.push_back(Integer("median_kernel", 1, 5, "median filter side: 1 (off), 3 or 5",
                        [](C& c) { return &c.depth.median_kernel; }));
    k.push_back(Real("max_depth_range_mm", 0, 1000, "epsilon_c: a quad splits above this range",
                     [](C& c) { return &c.depth.max_depth_range_mm; }));
    k.push_back(Integer("max_quad_size", 1, 256, "root quad side, a power of two",
                        [](C& c) { return &c.depth.max_quad_size; }));
    k.push_back(Integer("min_quad_size", 1, 256, "smallest quad side, a power of two",
                        [](C& c) { return &c.depth.min_quad_size; }));
    k.push_back(Real("weight_collision", 0, 1000, "w_c of equation 2",
                     [](C& c) { return &c.weights.collision; }));
    k.push_back(Real("weight_limits", 0, 1000, "w_l of equation 2",
                     [](C& c) { return &c.weights.limits; }));
    k.push_back(Real("weight_smoothness", 0, 1000, "w_s of equation 2",
                     [](C& c) { return &c.weights.smoothness; }));
    k.push_back(Real("weight_coupling", 0, 1000, "w_cpl: DIP flexion following PIP (not in paper)",
                     [](C& c) { return &c.weights.coupling; }));
    k.push_back(Real("weight_abduction_flexion", 0, 1000,
                     "w_abf: MCP abduction limit shrinking in flexion (not in paper)",
                     [](C& c) { return &c.weights.abduction_flexion; }));
    k.push_back(Real("exclusivity_cap", 0, 100, "E_sim soft exclusivity cap T_q / R_q, 0: off",
                     [](C& c) { return &c.energy_options.exclusivity.cap_scale; }));
    k.push_back(Real("exclusivity_sharpness", 0.5, 64, "n of the exclusivity's saturation",
                     [](C& c) { return &c.energy_options.exclusivity.sharpness; }));
    k.push_back(Real("surface_depth_scale", 0, 3, "k of E_sim's surface depth z - k sigma",
                     [](C& c) { return &c.energy_options.surface_depth_scale; }));
    k.push_back(Real("collision_sigma_scale", 0.1, 3, "E_col's sigmas, times the model's",
                     [](C& c) { return &c.energy_options.collision_sigma_scale; }));
    k.push_back(Real("collision_contact", 0, 3,
                     "E_col counts overlap beyond spheres at this x touching, 0: all",
                     [](C& c) { return &c.energy_options.collision_contact; }));
    k.push_back(Real("collision_thumb_contact_scale", 0.1, 3,
                     "collision_contact between thumb and finger Gaussians, times this",
                     [](C& c) { return &c.energy_options.collision_thumb_contact_scale; }));
    k.push_back(Real("coupling_ratio", 0, 2, "E_cpl's DIP / PIP flexion ratio",
                     [](C& c) { return &c.energy_options.coupling_ratio; }));
    k.push_back(Real("abduction_reduction", 0, 1, "share of the MCP abduction limit lost at 90 deg",
                     [](C& c) { return &c.energy_options.abduction_reduction; }));
    k.push_back(Real("exponent_cutoff", 0.5, 100, "overlap pairs beyond exp(-cutoff) are skipped",
                     [](C& c) { return &c.exponent_cutoff; }));
    k.push_back(Integer("iterations", 0, 1000, "optimizer iterations per particle and frame",
                        [](C& c) { return &c.optimizer.iterations; }));
    k.push_back(Real("translation_step_mm", 1e-6, 100, "first step of translation DOFs",
                     [](C& c) { return &c.optimizer.translation_step_mm; }));
    k.push_back(Real("global_rotation_step", 1e-6, 1, "first step of global rotations, rad",
                     [](C& c) { return &c.optimizer.global_rotation_step; }));
    k.push_back(Real("joint_step", 1e-6, 1, "first step of joint angles, rad",
                     [](C& c) { return &c.optimizer.joint_step; }));
    k.push_back(Real("step_grow", 1, 10, "step factor while a derivative keeps its sign",
                     [](C& c) { return &c.optimizer.grow; }));
    k.push_back(Real("step_shrink", 1e-6, 0.999999, "step factor when a derivative flips",
                     [](C& c) { return &c.optimizer.shrink; }));
    k.push_back(Integer("particles", 1, 64, "pose particles per frame",
                        [](C& c) { return &c.particles.count; }));
    k.push_back(Real("particle_alpha_mean", -10, 10, "mean extrapolation factor",
                     [](C& c) { return &c.particles.alpha_mean; }));
    k.push_back(Real("particle_alpha_sigma", 0, 10, "spread of the extrapolation factors",
                     [](C& c) { return &c.particles.alpha_sigma; }));
    Key seed = Base("seed", KeyType::kInteger, 0, 1.8e19, "particle random seed");
    seed.seed = [](C& c) { return &c.particles.seed; };
    k.push_back(seed);
    k.push_back(Integer("min_blob_pixels", 1, 1e7, "pixels of the smallest hand blob",
                        [](C& c) { return &c.initialization.min_blob_pixels; }));
    k.push_back(Integer("init_iterations", 0, 1000, "iterations per initial orientation",
                        [](C& c) { return &c.initialization.iterations; }));
    k.push_back(Integer("init_final_iterations", 0, 1000, "iterations on the best orientation",
                        [](C& c) { return &c.initialization.final_iterations; }));
    k.push_back(Real("lost_energy", -kHuge, kHuge, "energy below which a frame counts as bad",
                     [](C& c) { return &c.initialization.lost_energy; }));
    k.push_back(Integer("lost_frames", 1, 100000, "bad frames in a row before lost",
                        [](C& c) { return &c.initialization.lost_frames; }));
    k.push_back(Real("reinitialize_energy", -kHuge, kHuge, "energy that ends a loss",
                     [](C& c) { return &c.initialization.reinitialize_energy; }));
    k.push_back(Boolean("fit_hand_shape", "per-user hand model fitting (section 6)",
                        [](C& c) { return &c.hand_fit.enabled; }));
    k.push_back(Integer("fit_frames", 1, 100, "frames the hand fit uses",
                        [](C& c) { return &c.hand_fit.frames; }));
    k.push_back(Real("fit_min_scale", 0.3, 1, "smallest scale the fit tries",
                     [](C& c) { return &c.hand_fit.min_scale; }));
    k.push_back(Real("fit_max_scale", 1, 3, "largest scale the fit tries",
                     [](C& c) { return &c.hand_fit.max_scale; }));
    k.push_back(Integer("fit_steps", 2, 101, "values tried per scale",
                        [](C& c) { return &c.hand_fit.steps; }));
    k.push_back(Integer("fit_rounds", 1, 10, "passes over the three scales",
                        [](C& c) { return &c.hand_fit.rounds; }));
    k.push_back(Integer("fit_pose_iterations", 0, 100, "pose iterations per fit candidate",
                        [](C& c) { return &c.hand_fit.pose_iterations; }));
    k.push_back(Boolean("fit_retrack",
                        "re-initialize the fit's last frame with the model found, search around it",
                        [](C& c) { return &c.hand_fit.retrack; }));
    k.push_back(Text(
        "mode", "depth_only|late_fusion",
        "depth_only: every particle on the depth energy; late_fusion: one on the "
        "detection-guided energy (needs a forest)",
        [](const C& c) { return std::string(TrackerModeName(c.detection.mode)); },
        [](C& c, const std::string& v) { c.detection.mode = ParseMode(v); }));
    k.push_back(Text(
        "forest", "path", "the decision forest's model file (late_fusion)",
        [](const C& c) { return c.detection.forest_path; },
        [](C& c, const std::string& v) { c.detection.forest_path = v; }));
    k.push_back(Real("radius_of_influence_mm", 1, 10000, "R_i of the label similarity factor",
                     [](C& c) { return &c.detection.radius_of_influence_mm; }));
    k.push_back(Integer("guided_particles", 1, 63,
                        "particles on the detection-guided energy (late_fusion)",
                        [](C& c) { return &c.detection.guided_particles; }));
    k.push_back(Integer("guided_refine_iterations", 0, 1000,
                        "depth-only iterations after a guided particle's own (late_fusion)",
                        [](C& c) { return &c.detection.guided_refine_iterations; }));
    k.push_back(Integer("votes_per_side", 0, 64,
                        "a quad's label vote samples this many pixels per side (0: all)",
                        [](C& c) { return &c.detection.votes_per_side; }));
    k.push_back(Boolean("guide_initialization",
                        "initialization also tries the detection-guided energy (late_fusion)",
                        [](C& c) { return &c.detection.guide_initialization; }));
    k.push_back(Real("guided_win_margin", 0, 1,
                     "a guided particle wins by more than this depth-only energy (late_fusion)",
                     [](C& c) { return &c.detection.guided_win_margin; }));
    k.push_back(Boolean("guided_own_track",
                        "guided particles start from their own last poses (late_fusion)",
                        [](C& c) { return &c.detection.guided_own_track; }));
    k.push_back(
        Integer("threads", 1, 64, "threads for the particles", [](C& c) { return &c.threads; }));
    return k;
  }();
  return keys;
}

const Key& FindKey(std::string_view name) {
  for (const Key& key : Keys()) {
    if (name == key.name) return key;
  }
  std::string known;
  for (const Key& key : Keys()) known += std::string(known.empty() ? "" : ", ") + key.name;
  throw std::invalid_argument("unknown tracker key '" + std::string(name) + "' (known: " + known +
                              ")");
}

std::string Format(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

std::string RangeText(const Key& key) {
  if (key.type == KeyType::kBoolean) return "true|false";
  if (key.type == KeyType::kText) return key.range_text;
  if (key.seed) return "[0, 2^64)";
  return "[" + Format(key.lower) + ", " + Format(key.upper) + "]";
}

[[noreturn]] void Refuse(const Key& key, const std::string& value, const std::string& problem) {
  throw std::invalid_argument("tracker key '" + std::string(key.name) + "': value " + value + " " +
                              problem);
}

void CheckRange(const Key& key, double value) {
  if (!(value >= key.lower && value <= key.upper)) {
    Refuse(key, Format(value), "is outside " + RangeText(key));
  }
}

bool IsPowerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

}  // namespace

void ValidateTrackerConfig(const TrackerConfig& config) {
  TrackerConfig copy = config;  // the key table reads through mutable pointers
  for (const Key& key : Keys()) {
    if (key.real) CheckRange(key, *key.real(copy));
    if (key.integer) CheckRange(key, *key.integer(copy));
  }
  const auto fail = [](const std::string& message) {
    throw std::invalid_argument("tracker config: " + message);
  };
  if (!(config.depth.near_mm < config.depth.far_mm)) fail("near_mm must be below far_mm");
  const int median = config.depth.median_kernel;
  if (median != 1 && median != 3 && median != 5) fail("median_kernel must be 1, 3 or 5");
  if (!IsPowerOfTwo(config.depth.max_quad_size) || !IsPowerOfTwo(config.depth.min_quad_size) ||
      config.depth.min_quad_size > config.depth.max_quad_size) {
    fail("max_quad_size and min_quad_size must be powers of two with min <= max");
  }
  if (!(config.hand_fit.min_scale < config.hand_fit.max_scale)) {
    fail("fit_min_scale must be below fit_max_scale");
  }
  if (config.detection.mode == TrackerMode::kLateFusion &&
      config.detection.guided_particles > config.particles.count) {
    fail("guided_particles (" + std::to_string(config.detection.guided_particles) +
         ") must be at most particles (" + std::to_string(config.particles.count) +
         "); equal to it, no particle is depth-only (the guided energy alone, an ablation)");
  }
}

void SetTrackerKey(TrackerConfig* config, std::string_view name, std::string_view text) {
  const Key& key = FindKey(name);
  const std::string value(text);
  if (key.type == KeyType::kText) {
    try {
      key.set_text(*config, value);
    } catch (const std::invalid_argument& error) {
      Refuse(key, "'" + value + "'", error.what());
    }
    return;
  }
  if (key.type == KeyType::kBoolean) {
    if (value == "true" || value == "1") {
      *key.boolean(*config) = true;
    } else if (value == "false" || value == "0") {
      *key.boolean(*config) = false;
    } else {
      Refuse(key, "'" + value + "'", "is not true or false");
    }
    return;
  }
  if (key.seed) {
    std::uint64_t seed = 0;
    const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), seed);
    if (value.empty() || error != std::errc() || end != value.data() + value.size()) {
      Refuse(key, "'" + value + "'", "is not an integer in " + RangeText(key));
    }
    *key.seed(*config) = seed;
    return;
  }
  if (key.type == KeyType::kInteger) {
    long long parsed = 0;
    const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), parsed);
    if (value.empty() || error != std::errc() || end != value.data() + value.size()) {
      Refuse(key, "'" + value + "'", "is not an integer");
    }
    CheckRange(key, static_cast<double>(parsed));
    *key.integer(*config) = static_cast<int>(parsed);
    return;
  }
  char* end = nullptr;
  const double parsed = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(parsed)) {
    Refuse(key, "'" + value + "'", "is not a finite number");
  }
  CheckRange(key, parsed);
  *key.real(*config) = parsed;
}

TrackerConfig TrackerConfigFromMap(const std::map<std::string, std::string>& values,
                                   const TrackerConfig& base) {
  TrackerConfig config = base;
  for (const auto& [key, value] : values) SetTrackerKey(&config, key, value);
  ValidateTrackerConfig(config);
  return config;
}

std::string_view TrackerModeName(TrackerMode mode) {
  return mode == TrackerMode::kDepthOnly ? "depth_only" : "late_fusion";
}

std::pair<std::string, std::string> SplitKeyValue(std::string_view text) {
  const size_t equals = text.find('=');
  if (equals == std::string_view::npos || equals == 0) {
    throw std::invalid_argument("tracker setting '" + std::string(text) +
                                "' is not of the form KEY=VALUE");
  }
  return {std::string(text.substr(0, equals)), std::string(text.substr(equals + 1))};
}

std::map<std::string, std::string> TrackerConfigValues(const TrackerConfig& config) {
  TrackerConfig copy = config;
  std::map<std::string, std::string> values;
  for (const Key& key : Keys()) {
    if (key.real) values[key.name] = Format(*key.real(copy));
    if (key.integer) values[key.name] = std::to_string(*key.integer(copy));
    if (key.boolean) values[key.name] = *key.boolean(copy) ? "true" : "false";
    if (key.seed) values[key.name] = std::to_string(*key.seed(copy));
    if (key.get_text) values[key.name] = key.get_text(copy);
  }
  return values;
}

std::string TrackerKeysHelp() {
  std::string help;
  for (const Key& key : Keys()) {
    const char* type = key.type == KeyType::kReal      ? "real"
                       : key.type == KeyType::kInteger ? "integer"
                       : key.type == KeyType::kText    ? "text"
                                                       : "boolean";
    help += std::string("  ") + key.name + " (" + type + " " + RangeText(key) +
            "): " + key.meaning + "\n";
  }
  return help;
}

}  // namespace handloop::tracker

#include "tracker/tracker_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace handloop::tracker {
namespace {

std::string ErrorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(TrackerConfigTest, DefaultsAreValidAndThePapers) {
  const TrackerConfig config;
  EXPECT_NO_THROW(ValidateTrackerConfig(config));
  EXPECT_EQ(config.weights.collision, 1.0);
  EXPECT_EQ(config.weights.limits, 0.2);
  EXPECT_EQ(config.weights.smoothness, 1.0);
  EXPECT_EQ(config.optimizer.iterations, 10);
  EXPECT_EQ(config.particles.count, 3);  // late fusion: 2 depth-only, 1 guided
  EXPECT_EQ(config.detection.mode, TrackerMode::kLateFusion);
  EXPECT_EQ(config.detection.radius_of_influence_mm, 200.0);
  EXPECT_EQ(config.depth.max_depth_range_mm, 20.0);
}

TEST(TrackerConfigTest, SetsEveryKindOfKey) {
  const TrackerConfig config = TrackerConfigFromMap({{"iterations", "25"},
                                                     {"weight_collision", "0.5"},
                                                     {"fit_hand_shape", "true"},
                                                     {"seed", "18446744073709551615"},
                                                     {"far_mm", "800"}});
  EXPECT_EQ(config.optimizer.iterations, 25);
  EXPECT_EQ(config.weights.collision, 0.5);
  EXPECT_TRUE(config.hand_fit.enabled);
  EXPECT_EQ(config.particles.seed, 18446744073709551615ULL);
  EXPECT_EQ(config.depth.far_mm, 800.0);
}

// The anatomical energy (energy.h) from keys alone.
TEST(TrackerConfigTest, EnergyKeysSetTheAnatomicalEnergy) {
  const TrackerConfig config = TrackerConfigFromMap({{"weight_collision", "5"},
                                                     {"weight_coupling", "0.3"},
                                                     {"weight_abduction_flexion", "0.3"},
                                                     {"exclusivity_cap", "0.5"},
                                                     {"exclusivity_sharpness", "4"},
                                                     {"collision_contact", "1"},
                                                     {"collision_thumb_contact_scale", "1"},
                                                     {"collision_sigma_scale", "1"},
                                                     {"surface_depth_scale", "1"},
                                                     {"coupling_ratio", "0.6666666666666666"},
                                                     {"abduction_reduction", "0.8"}});
  const EnergySettings anatomical = AnatomicalEnergy();
  EXPECT_EQ(config.weights.collision, anatomical.weights.collision);
  EXPECT_EQ(config.weights.coupling, anatomical.weights.coupling);
  EXPECT_EQ(config.weights.abduction_flexion, anatomical.weights.abduction_flexion);
  const EnergyOptions& o = config.energy_options;
  EXPECT_EQ(o.exclusivity.cap_scale, anatomical.options.exclusivity.cap_scale);
  EXPECT_EQ(o.exclusivity.sharpness, anatomical.options.exclusivity.sharpness);
  EXPECT_EQ(o.collision_contact, anatomical.options.collision_contact);
  EXPECT_EQ(o.collision_thumb_contact_scale, anatomical.options.collision_thumb_contact_scale);
  EXPECT_EQ(o.collision_sigma_scale, anatomical.options.collision_sigma_scale);
  EXPECT_EQ(o.surface_depth_scale, anatomical.options.surface_depth_scale);
  EXPECT_NEAR(o.coupling_ratio, anatomical.options.coupling_ratio, 1e-15);
  EXPECT_EQ(o.abduction_reduction, anatomical.options.abduction_reduction);
  // The defaults are the paper's energy.
  const TrackerConfig defaults;
  EXPECT_EQ(defaults.weights.coupling, 0.0);
  EXPECT_EQ(defaults.weights.abduction_flexion, 0.0);
  EXPECT_EQ(defaults.energy_options.exclusivity.cap_scale, 0.0);
  EXPECT_EQ(defaults.energy_options.collision_contact, 0.0);
  EXPECT_EQ(defaults.energy_options.collision_thumb_contact_scale, 1.0);
  EXPECT_THROW(TrackerConfigFromMap({{"collision_thumb_contact_scale", "0"}}),
               std::invalid_argument);
  EXPECT_THROW(TrackerConfigFromMap({{"collision_sigma_scale", "0"}}), std::invalid_argument);
  EXPECT_THROW(TrackerConfigFromMap({{"exclusivity_sharpness", "0"}}), std::invalid_argument);
}

TEST(TrackerConfigTest, ValuesRoundTripThroughText) {
  TrackerConfig config;
  config.exponent_cutoff = 7.25;
  config.particles.alpha_sigma = 0.1;
  config.hand_fit.steps = 5;
  config.energy_options = AnatomicalEnergy().options;
  const TrackerConfig back = TrackerConfigFromMap(TrackerConfigValues(config));
  EXPECT_EQ(TrackerConfigValues(back), TrackerConfigValues(config));
  EXPECT_EQ(back.exponent_cutoff, 7.25);
  EXPECT_EQ(back.particles.alpha_sigma, 0.1);
  // Help names every key.
  const std::string help = TrackerKeysHelp();
  for (const auto& [key, value] : TrackerConfigValues(config)) {
    EXPECT_NE(help.find("  " + key + " ("), std::string::npos) << key;
  }
}

TEST(TrackerConfigTest, RefusesBadKeysAndValuesNamingThem) {
  TrackerConfig config;
  const auto set = [&](const char* key, const char* value) {
    return ErrorOf([&] { SetTrackerKey(&config, key, value); });
  };
  EXPECT_NE(set("iteratons", "3").find("unknown tracker key 'iteratons'"), std::string::npos);
  EXPECT_NE(set("iteratons", "3").find("iterations"), std::string::npos);  // lists the known
  EXPECT_NE(set("weight_collision", "nan").find("'weight_collision'"), std::string::npos);
  EXPECT_NE(set("weight_collision", "inf").find("not a finite number"), std::string::npos);
  EXPECT_NE(set("weight_collision", "-1").find("outside [0, 1000]"), std::string::npos);
  EXPECT_NE(set("iterations", "2.5").find("not an integer"), std::string::npos);
  EXPECT_NE(set("iterations", "").find("not an integer"), std::string::npos);
  EXPECT_NE(set("particles", "0").find("outside [1, 64]"), std::string::npos);
  EXPECT_NE(set("fit_hand_shape", "yes").find("not true or false"), std::string::npos);
  EXPECT_NE(set("seed", "-1").find("'seed'"), std::string::npos);
  EXPECT_EQ(TrackerConfigValues(config), TrackerConfigValues(TrackerConfig()));  // unchanged
  EXPECT_THROW(SplitKeyValue("iterations"), std::invalid_argument);
  EXPECT_THROW(SplitKeyValue("=3"), std::invalid_argument);
  EXPECT_EQ(SplitKeyValue("a=b=c"), (std::pair<std::string, std::string>("a", "b=c")));
}

TEST(TrackerConfigTest, ValidationCatchesNanAndInconsistencySetInCode) {
  TrackerConfig config;
  config.weights.smoothness = std::nan("");
  EXPECT_NE(ErrorOf([&] { ValidateTrackerConfig(config); }).find("weight_smoothness"),
            std::string::npos);
  config = TrackerConfig();
  config.optimizer.joint_step = std::nan("");
  EXPECT_NE(ErrorOf([&] { ValidateTrackerConfig(config); }).find("joint_step"), std::string::npos);
  config = TrackerConfig();
  config.depth.near_mm = 700;
  EXPECT_NE(ErrorOf([&] { ValidateTrackerConfig(config); }).find("near_mm"), std::string::npos);
  config = TrackerConfig();
  config.depth.max_quad_size = 12;
  EXPECT_NE(ErrorOf([&] { ValidateTrackerConfig(config); }).find("powers of two"),
            std::string::npos);
  config = TrackerConfig();
  config.depth.median_kernel = 4;
  EXPECT_THROW(ValidateTrackerConfig(config), std::invalid_argument);
  EXPECT_THROW(TrackerConfigFromMap({{"near_mm", "650"}}), std::invalid_argument);
}

}  // namespace
}  // namespace handloop::tracker

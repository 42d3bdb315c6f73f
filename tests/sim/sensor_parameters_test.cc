#include "sim/sensor_parameters.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/input_error.h"
#include "tests/sim/test_hands.h"
#include "tests/sim/test_helpers.h"

namespace handloop::sim {
namespace {

using testing::InputErrorMessage;

using ::testing::HasSubstr;

std::string WriteFile(const std::string& name, const std::string& text) {
  // One directory per test: ctest runs tests in parallel.
  static const std::string dir =
      testing::FreshTempDir(std::string("sensor_parameters_") +
                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(SensorProfileTest, BuiltInProfilesLoadAndDiffer) {
  EXPECT_EQ(BuiltInSensorProfiles(), (std::vector<std::string>{"ideal", "senz3d", "senz3d_harsh"}));
  const SensorProfile ideal = LoadSensorProfile("ideal");
  const SensorProfile senz3d = LoadSensorProfile("senz3d");
  const SensorProfile harsh = LoadSensorProfile("senz3d_harsh");
  EXPECT_EQ(ideal.name, "ideal");
  // `ideal` is the default-constructed parameters: no effect at all.
  EXPECT_EQ(ideal.parameters, SensorParameters());
  EXPECT_NE(senz3d.parameters, ideal.parameters);
  EXPECT_NE(harsh.parameters, senz3d.parameters);
  EXPECT_GT(senz3d.parameters.supersample, 1);
  EXPECT_GT(senz3d.parameters.depth_noise_mm_at_300mm, 0.0);
  EXPECT_EQ(senz3d.parameters.saturation_mm, 150.0);
  EXPECT_EQ(senz3d.parameters.far_limit_mm, 1000.0);
  // Harsh is harsher on every axis the issue names.
  EXPECT_GT(harsh.parameters.depth_noise_mm_at_300mm, senz3d.parameters.depth_noise_mm_at_300mm);
  EXPECT_GT(harsh.parameters.min_amplitude, senz3d.parameters.min_amplitude);
  EXPECT_GT(harsh.parameters.footprint_px, senz3d.parameters.footprint_px);
}

TEST(SensorProfileTest, OverridesAreCheckedAndRecorded) {
  SensorProfile profile = LoadSensorProfile("senz3d");
  SetSensorKey("depth_noise_mm_at_300mm", "2.5", &profile);
  SetSensorKey("invalid_codes", "depthsense", &profile);
  EXPECT_EQ(profile.parameters.depth_noise_mm_at_300mm, 2.5);
  EXPECT_TRUE(profile.parameters.depthsense_codes);
  EXPECT_EQ(profile.overrides,
            (std::vector<std::string>{"depth_noise_mm_at_300mm=2.5", "invalid_codes=depthsense"}));
  const nlohmann::json json = nlohmann::json::parse(SensorProfileJson(profile));
  EXPECT_EQ(json["name"], "senz3d");
  EXPECT_EQ(json["parameters"]["depth_noise_mm_at_300mm"], 2.5);
  EXPECT_EQ(json["parameters"]["invalid_codes"], "depthsense");
  EXPECT_EQ(json["parameters"].size(), SensorKeyValues(profile.parameters).size());
}

TEST(SensorProfileTest, BadKeysAndValuesNameTheKey) {
  SensorParameters parameters;
  EXPECT_THAT(InputErrorMessage([&] { SetSensorKey("sigma", "1", &parameters); }),
              HasSubstr("unknown sensor key 'sigma'"));
  EXPECT_THAT(
      InputErrorMessage([&] { SetSensorKey("depth_noise_mm_at_300mm", "-1", &parameters); }),
      HasSubstr("sensor key 'depth_noise_mm_at_300mm': value -1 is outside [0, 50]"));
  EXPECT_THAT(InputErrorMessage([&] { SetSensorKey("supersample", "0", &parameters); }),
              HasSubstr("sensor key 'supersample': value 0 is outside [1, 8]"));
  EXPECT_THAT(InputErrorMessage([&] { SetSensorKey("supersample", "2.5", &parameters); }),
              HasSubstr("'2.5' is not an integer"));
  EXPECT_THAT(InputErrorMessage([&] { SetSensorKey("albedo_hand", "nan", &parameters); }),
              HasSubstr("sensor key 'albedo_hand'"));
  EXPECT_THAT(InputErrorMessage([&] { SetSensorKey("invalid_codes", "none", &parameters); }),
              HasSubstr("not one of zero, depthsense"));
  EXPECT_EQ(parameters, SensorParameters());  // nothing was half-set
  EXPECT_THAT(InputErrorMessage([] { LoadSensorProfile("kinect"); }),
              HasSubstr("unknown sensor profile 'kinect' (built-in: ideal, senz3d, senz3d_harsh"));
}

TEST(SensorProfileTest, UserFileStartsFromItsBase) {
  const std::string path = WriteFile("mine.yaml",
                                     "name: mine\n"
                                     "base: senz3d_harsh\n"
                                     "parameters:\n"
                                     "  supersample: 2\n");
  const SensorProfile profile = LoadSensorProfile(path);
  SensorParameters expected = LoadSensorProfile("senz3d_harsh").parameters;
  expected.supersample = 2;
  EXPECT_EQ(profile.parameters, expected);
  EXPECT_EQ(profile.name, path);
  // Without a base the default profile is the start.
  const std::string plain = WriteFile("plain.yaml", "parameters:\n  min_amplitude: 0.1\n");
  EXPECT_EQ(LoadSensorProfile(plain).parameters.depth_noise_mm_at_300mm,
            LoadSensorProfile("senz3d").parameters.depth_noise_mm_at_300mm);
}

TEST(SensorProfileTest, BadFilesNameFileLineAndKey) {
  const std::string unknown =
      WriteFile("unknown.yaml", "parameters:\n  supersample: 2\n  gain: 3\n");
  EXPECT_THAT(InputErrorMessage([&] { LoadSensorProfile(unknown); }),
              HasSubstr(unknown + ":3: unknown sensor key 'gain'"));
  const std::string range =
      WriteFile("range.yaml", "base: ideal\nparameters:\n  footprint_px: 9\n");
  EXPECT_THAT(InputErrorMessage([&] { LoadSensorProfile(range); }),
              HasSubstr(range + ":3: sensor key 'footprint_px': value 9 is outside [0.5, 2]"));
  const std::string top = WriteFile("top.yaml", "nmae: x\n");
  EXPECT_THAT(InputErrorMessage([&] { LoadSensorProfile(top); }),
              HasSubstr(top + ":1: unknown profile key 'nmae'"));
  const std::string base = WriteFile("base.yaml", "base: kinect\n");
  EXPECT_THAT(InputErrorMessage([&] { LoadSensorProfile(base); }),
              HasSubstr("unknown base profile 'kinect'"));
  const std::string broken = WriteFile("broken.yaml", "parameters: [1, 2\n");
  EXPECT_THAT(InputErrorMessage([&] { LoadSensorProfile(broken); }), HasSubstr(broken + ":"));
  const std::string list = WriteFile("list.yaml", "parameters:\n  supersample: [1, 2]\n");
  EXPECT_THAT(InputErrorMessage([&] { LoadSensorProfile(list); }),
              HasSubstr(list + ":2: sensor key 'supersample' needs a single value"));
}

// Keys that are lists or maps (YAML's complex keys `? KEY`): found by
// fuzz/sensor_profile_fuzzer.cc, the committed input a mutated senz3d.yaml. yaml-cpp's
// TypedBadConversion escaped, naming neither the file nor the line.
TEST(SensorProfileTest, KeysThatAreNotWordsNameFileAndLine) {
  const std::string found = std::string(HANDLOOP_SOURCE_DIR) +
                            "/tests/data/fuzz_regressions/sensor_profile_complex_key.yaml";
  EXPECT_THAT(InputErrorMessage([&] { LoadSensorProfile(found); }),
              HasSubstr(found + ":9: keys must be plain words"));
  const std::string top = WriteFile("complex_top.yaml", "? [name]\n: x\n");
  EXPECT_THAT(InputErrorMessage([&] { LoadSensorProfile(top); }),
              HasSubstr(top + ":1: keys must be plain words"));
  const std::string nested =
      WriteFile("complex_nested.yaml", "parameters:\n  ? {supersample: 2}\n  : 3\n");
  EXPECT_THAT(InputErrorMessage([&] { LoadSensorProfile(nested); }),
              HasSubstr(nested + ":2: keys must be plain words"));
}

TEST(SensorProfileTest, HelpListsEveryKey) {
  const std::string help = SensorKeysHelp();
  for (const auto& [key, value] : SensorKeyValues(SensorParameters())) {
    EXPECT_THAT(help, HasSubstr(key));
  }
}

}  // namespace
}  // namespace handloop::sim

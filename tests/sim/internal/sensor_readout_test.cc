#include "sim/internal/sensor_readout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <vector>

#include "sim/random.h"
#include "sim/tof_sensor.h"

namespace handloop::sim::internal {
namespace {

TEST(SensorReadoutTest, VectorAndScalarReadOutsAgreeBitwise) {
  // Random rows that visit every status, odd widths for the scalar tail.
  for (const bool codes : {false, true}) {
    ReadoutRules rules;
    rules.min_amplitude = 0.06f;
    rules.saturation_mm = 150.f;
    rules.far_limit_mm = 1000;
    rules.step_mm = codes ? 3 : 1;
    rules.low_confidence_code = codes ? kDepthSenseLowConfidence : 0;
    rules.saturated_code = codes ? kDepthSenseSaturated : 0;
    for (int width : {1, 4, 7, 333}) {
      std::vector<float> z(width), amplitude(width), measured_z(width), measured_amplitude(width);
      for (int x = 0; x < width; ++x) {
        const auto bits = RandomBits(3, RandomStream::kSensorDepthNoise, width, x);
        z[x] = bits[0] % 8 == 0 ? 0.f : static_cast<float>(UniformFromBits(bits[0]) * 1300.0);
        amplitude[x] = bits[1] % 10 == 0 ? 0.f : static_cast<float>(UniformFromBits(bits[1]) * 0.3);
        measured_z[x] = z[x] + static_cast<float>(StandardNormalFromBits(bits[2]) * 20.0);
        measured_amplitude[x] =
            amplitude[x] + static_cast<float>(StandardNormalFromBits(bits[3]) * 0.05);
      }
      std::vector<std::uint16_t> depth(width), depth_scalar(width);
      std::vector<float> out(width), out_scalar(width);
      std::vector<std::uint8_t> status(width), status_scalar(width);
      ReadOutRow(rules, z.data(), amplitude.data(), measured_z.data(), measured_amplitude.data(),
                 width, depth.data(), out.data(), status.data());
      ReadOutRowScalar(rules, z.data(), amplitude.data(), measured_z.data(),
                       measured_amplitude.data(), width, depth_scalar.data(), out_scalar.data(),
                       status_scalar.data());
      EXPECT_EQ(depth, depth_scalar) << width;
      EXPECT_EQ(status, status_scalar) << width;
      for (int x = 0; x < width; ++x) {
        EXPECT_EQ(std::memcmp(&out[x], &out_scalar[x], sizeof(float)), 0) << x;
      }
      if (width == 333) {
        for (std::uint8_t s = kPixelValid; s <= kPixelOutOfRange; ++s) {
          EXPECT_GT(std::count(status.begin(), status.end(), s), 0) << int(s);
        }
      }
    }
  }
}

TEST(SensorReadoutTest, ReturnSpanIsFromTheFirstToTheLastReturn) {
  // Sparse returns (amplitude and z both > 0; either alone, NaN or -0 is none) in
  // rows of every width up to 21, from every start.
  const float values[] = {0.f, -0.f, 1.f, -1.f, std::numeric_limits<float>::quiet_NaN()};
  for (int width = 0; width <= 21; ++width) {
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<float> z(width), amplitude(width);
      for (int x = 0; x < width; ++x) {
        const auto bits = RandomBits(3, RandomStream::kSensorDepthNoise, trial, width * 32 + x);
        z[x] = bits[0] % 4 == 0 ? values[bits[1] % 5] : 1.f;
        amplitude[x] = bits[2] % 3 == 0 ? 1.f : values[bits[3] % 5];
      }
      const auto returned = [&](int x) { return amplitude[x] > 0.f && z[x] > 0.f; };
      for (int start = 0; start <= width; ++start) {
        int expected_begin = start, expected_end = width;
        while (expected_begin < expected_end && !returned(expected_begin)) ++expected_begin;
        while (expected_end > expected_begin && !returned(expected_end - 1)) --expected_end;
        int begin = start, end = width;
        ReturnSpan(z.data(), amplitude.data(), &begin, &end);
        EXPECT_EQ(begin, expected_begin) << width << " " << trial << " " << start;
        EXPECT_EQ(end, expected_end) << width << " " << trial << " " << start;
      }
    }
  }
}

TEST(SensorReadoutTest, AppliesTheRulesInOrder) {
  ReadoutRules rules;
  rules.min_amplitude = 0.1f;
  rules.saturation_mm = 150.f;
  rules.far_limit_mm = 1000;
  rules.low_confidence_code = kDepthSenseLowConfidence;
  rules.saturated_code = kDepthSenseSaturated;
  // valid, half-up rounding, saturated (even with low amplitude), low confidence,
  // out of range, no return.
  const std::vector<float> z = {400.f, 400.f, 140.f, 400.f, 1200.f, 0.f};
  const std::vector<float> amplitude = {0.2f, 0.2f, 0.01f, 0.2f, 0.2f, 0.f};
  const std::vector<float> measured_z = {400.4f, 400.5f, 140.f, 400.f, 1200.f, 0.f};
  const std::vector<float> measured_amplitude = {0.2f, 0.2f, 0.01f, 0.05f, 0.2f, 0.3f};
  std::vector<std::uint16_t> depth(6);
  std::vector<float> out(6);
  std::vector<std::uint8_t> status(6);
  ReadOutRow(rules, z.data(), amplitude.data(), measured_z.data(), measured_amplitude.data(), 6,
             depth.data(), out.data(), status.data());
  EXPECT_EQ(depth, (std::vector<std::uint16_t>{400, 401, 32002, 32001, 32001, 32001}));
  EXPECT_EQ(status,
            (std::vector<std::uint8_t>{kPixelValid, kPixelValid, kPixelSaturated,
                                       kPixelLowConfidence, kPixelOutOfRange, kPixelNoReturn}));
  EXPECT_EQ(out[5], 0.f);  // no return, no amplitude
}

}  // namespace
}  // namespace handloop::sim::internal

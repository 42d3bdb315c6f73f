// The last step of the time-of-flight sensor model (sim/tof_sensor.h): a row of
// noisy returns read out as the camera's depth, amplitude and per-pixel status.
// Internal to the sensor model, not public API.
#ifndef HANDLOOP_SIM_INTERNAL_SENSOR_READOUT_H_
#define HANDLOOP_SIM_INTERNAL_SENSOR_READOUT_H_

#include <cstdint>

namespace handloop::sim::internal {

struct ReadoutRules {
  float min_amplitude = 0.f;              // below: low confidence
  float saturation_mm = 0.f;              // nearer (noise-free z): saturated
  std::int32_t far_limit_mm = 65535;      // farther (quantized): out of range
  std::int32_t step_mm = 1;               // quantization step
  std::uint16_t low_confidence_code = 0;  // depth of no return, low confidence, out of range
  std::uint16_t saturated_code = 0;
};

// For each pixel: z and amplitude of the return before noise (amplitude 0 = no
// return), and measured_z and measured_amplitude after it. Writes depth (the
// quantized measured z, half up, where valid; else the rule's code), amplitude_out
// (measured amplitude, at least 0; 0 without a return) and status (PixelStatus; no
// return, then saturated, then low confidence, then out of range take precedence).
// ReadOutRow uses SSE2 four pixels at a time and gives exactly ReadOutRowScalar's
// bytes.
void ReadOutRow(const ReadoutRules& rules, const float* z, const float* amplitude,
                const float* measured_z, const float* measured_amplitude, int width,
                std::uint16_t* depth, float* amplitude_out, std::uint8_t* status);
void ReadOutRowScalar(const ReadoutRules& rules, const float* z, const float* amplitude,
                      const float* measured_z, const float* measured_amplitude, int width,
                      std::uint16_t* depth, float* amplitude_out, std::uint8_t* status);

// Narrows [*begin, *end) to the pixels from the first to the last with a return
// (amplitude > 0 and z > 0), empty without one: the span a row's noise is drawn and
// read out over. SSE2, four pixels at a time.
void ReturnSpan(const float* z, const float* amplitude, int* begin, int* end);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_SENSOR_READOUT_H_

// The time-of-flight sensor model: turns the renderer's ideal depth into what a
// Senz3D-like camera delivers (flying pixels, amplitude, confidence dropouts, axial
// noise, range limits, quantization, and the stress-test effects). sim/README.md
// describes every effect; sim/sensor_parameters.h lists the parameters.
//
// Every random draw is a pure function of (seed, stream, frame, pixel) (sim/random.h),
// so a frame is bitwise identical for any thread count and across runs.
#ifndef HANDLOOP_SIM_TOF_SENSOR_H_
#define HANDLOOP_SIM_TOF_SENSOR_H_

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>

#include "sim/camera.h"
#include "sim/render.h"
#include "sim/sensor_parameters.h"

namespace handloop::sim {

// Why a pixel of SensorFrame::status holds what it holds.
enum PixelStatus : std::uint8_t {
  kPixelValid = 0,
  kPixelNoReturn = 1,       // no surface in the footprint
  kPixelLowConfidence = 2,  // measured amplitude below min_amplitude
  kPixelSaturated = 3,      // nearer than saturation_mm
  kPixelOutOfRange = 4,     // farther than far_limit_mm
  kPixelBurst = 5,          // inside an injected burst of invalid pixels
};

// DepthSense SDK codes, written for invalid pixels when depthsense_codes is set.
inline constexpr std::uint16_t kDepthSenseLowConfidence = 32001;
inline constexpr std::uint16_t kDepthSenseSaturated = 32002;

struct SensorFrame {
  bool delivered = true;   // false: the frame was dropped, the images are empty
  double timestamp = 0.0;  // seconds, as the camera reports it (with timestamp jitter)
  cv::Mat depth;           // CV_16U mm of z; 0 (or a DepthSense code) = no measurement
  cv::Mat amplitude;       // CV_32F measured amplitude (1 = frontal albedo 1 at 300 mm)
  cv::Mat status;          // CV_8U PixelStatus
};

// Deterministic work and outcome counters of the last frame.
struct SensorStats {
  std::int64_t edge_pixels = 0;  // supersampled pixels, summed over exposure samples
  std::int64_t sub_rays = 0;
  std::int64_t valid = 0;
  std::int64_t no_return = 0;
  std::int64_t low_confidence = 0;
  std::int64_t saturated = 0;
  std::int64_t out_of_range = 0;
  std::int64_t burst = 0;
};

class TimeOfFlightSensor {
 public:
  // threads >= 1 (the output does not depend on it). Throws InputError on invalid
  // parameters, std::invalid_argument on bad intrinsics or threads.
  TimeOfFlightSensor(const CameraIntrinsics& intrinsics, const SensorParameters& parameters,
                     std::uint64_t seed, int threads = 1);
  ~TimeOfFlightSensor();
  TimeOfFlightSensor(const TimeOfFlightSensor&) = delete;
  TimeOfFlightSensor& operator=(const TimeOfFlightSensor&) = delete;

  // What each render given to AddExposure must hold.
  static RenderOutputs RequiredOutputs();

  // Times within the exposure, relative to the frame's timestamp, at which the scene
  // is to be rendered for motion blur: exposure_samples instants centred on 0.
  std::vector<double> ExposureOffsets() const;

  // One frame: BeginFrame, then one AddExposure per ExposureOffsets() entry (the
  // renderer in the state that produced `ideal`: it traces the sub-rays), then
  // FinishFrame. frame_index keys the randomness; timestamp is the true capture time.
  void BeginFrame(std::uint32_t frame_index);
  void AddExposure(const RenderedFrame& ideal, const DepthRenderer& renderer);
  void FinishFrame(double timestamp, SensorFrame* frame);

  // The three calls above for a sensor without motion blur (exposure_samples 1).
  void Measure(const RenderedFrame& ideal, const DepthRenderer& renderer, std::uint32_t frame_index,
               double timestamp, SensorFrame* frame);

  const SensorParameters& parameters() const;
  const SensorStats& stats() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_TOF_SENSOR_H_

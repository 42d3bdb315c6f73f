// The simulator's camera: a posed hand and scene rendered and measured by the
// time-of-flight sensor model, with motion blur over the exposure when the sensor
// asks for it. What the closed loop, `handloop render` and the dataset use per frame.
#ifndef HANDLOOP_SIM_SIMULATED_CAMERA_H_
#define HANDLOOP_SIM_SIMULATED_CAMERA_H_

#include <cstdint>
#include <functional>

#include "sim/hand_frame_renderer.h"
#include "sim/tof_sensor.h"

namespace handloop::sim {

struct CapturedFrame {
  SensorFrame sensor;      // what the camera delivers: the only thing a tracker may see
  RenderedFrame ideal;     // the ideal render at the frame's time (depth, labels, ids)
  FrameGroundTruth truth;  // keypoints at the frame's time
};

class SimulatedCamera {
 public:
  // Keeps a reference to rig: it must outlive the camera. threads >= 1 for both the
  // renderer and the sensor; the output does not depend on it.
  SimulatedCamera(const HandRig& rig, const CameraIntrinsics& intrinsics,
                  const SensorParameters& sensor, std::uint64_t seed, int threads = 1);

  // The scene at a time (seconds): a pose and scene extras per instant.
  using SceneAt = std::function<SceneState(double time)>;

  // Captures frame `frame_index` taken at `time`: the scene is rendered at each
  // exposure instant around it (once without motion blur) and measured.
  void Capture(const SceneAt& scene_at, std::uint32_t frame_index, double time,
               CapturedFrame* frame);
  // The same for a scene that does not move.
  void Capture(const SceneState& scene, std::uint32_t frame_index, double time,
               CapturedFrame* frame);

  const TimeOfFlightSensor& sensor() const { return sensor_; }
  const HandFrameRenderer& renderer() const { return renderer_; }

 private:
  HandFrameRenderer renderer_;
  TimeOfFlightSensor sensor_;
  RenderedFrame sample_;  // an exposure sample's render, reused
};

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_SIMULATED_CAMERA_H_

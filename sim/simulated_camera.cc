#include "sim/simulated_camera.h"

#include <cmath>

namespace handloop::sim {

SimulatedCamera::SimulatedCamera(const HandRig& rig, const CameraIntrinsics& intrinsics,
                                 const SensorParameters& sensor, std::uint64_t seed, int threads)
    : renderer_(rig, intrinsics, threads), sensor_(intrinsics, sensor, seed, threads) {}

void SimulatedCamera::Capture(const SceneAt& scene_at, std::uint32_t frame_index, double time,
                              CapturedFrame* frame) {
  RenderOutputs outputs = TimeOfFlightSensor::RequiredOutputs();
  const std::vector<double> offsets = sensor_.ExposureOffsets();
  sensor_.BeginFrame(frame_index);
  bool have_ideal = false;
  for (double offset : offsets) {
    // The instant at the frame's time (the middle one of an odd count) is also the
    // frame's ideal render, with labels.
    const bool at_frame_time = offset == 0.0;
    RenderOutputs sample_outputs = outputs;
    sample_outputs.labels = at_frame_time;
    RenderedFrame* target = at_frame_time ? &frame->ideal : &sample_;
    const FrameGroundTruth truth =
        renderer_.Render(scene_at(time + offset), sample_outputs, target);
    sensor_.AddExposure(*target, renderer_.depth_renderer());
    if (at_frame_time) {
      frame->truth = truth;
      have_ideal = true;
    }
  }
  if (!have_ideal) {
    outputs.labels = true;
    frame->truth = renderer_.Render(scene_at(time), outputs, &frame->ideal);
  }
  sensor_.FinishFrame(time, &frame->sensor);
}

void SimulatedCamera::Capture(const SceneState& scene, std::uint32_t frame_index, double time,
                              CapturedFrame* frame) {
  Capture([&scene](double) { return scene; }, frame_index, time, frame);
}

}  // namespace handloop::sim

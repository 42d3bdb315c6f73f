#include "sim/faults.h"

#include <opencv2/imgproc.hpp>

#include "sim/random.h"

namespace handloop::sim {
namespace {

// One uniform draw in [0, 1) per (fault, frame, index): the fault's own stream.
double Uniform(std::uint64_t seed, const Fault& fault, int frame, std::uint32_t index) {
  const auto bits = RandomBits(seed, RandomStream::kFaults, static_cast<std::uint32_t>(frame),
                               index, static_cast<std::uint32_t>(fault.index));
  return UniformFromBits(bits[0]);
}

void InvalidateBlocks(const Fault& fault, std::uint64_t seed, int frame, SensorFrame* sensor) {
  const int block = fault.block_px;
  const int blocks_x = (sensor->depth.cols + block - 1) / block;
  const int blocks_y = (sensor->depth.rows + block - 1) / block;
  for (int by = 0; by < blocks_y; ++by) {
    for (int bx = 0; bx < blocks_x; ++bx) {
      const auto index = static_cast<std::uint32_t>(by * blocks_x + bx);
      if (Uniform(seed, fault, frame, index) >= fault.fraction) continue;
      const cv::Rect rect = cv::Rect(bx * block, by * block, block, block) &
                            cv::Rect(0, 0, sensor->depth.cols, sensor->depth.rows);
      sensor->depth(rect).setTo(0);
      if (!sensor->status.empty()) sensor->status(rect).setTo(kPixelBurst);
      if (!sensor->amplitude.empty()) sensor->amplitude(rect).setTo(0.0f);
    }
  }
}

void Resize(cv::Mat* image, const cv::Size& size) {
  if (image->empty()) return;
  cv::Mat resized;
  cv::resize(*image, resized, size, 0.0, 0.0, cv::INTER_NEAREST);
  *image = resized;
}

}  // namespace

const char* FaultKindName(FaultKind kind) {
  switch (kind) {
    case FaultKind::kDrop:
      return "drop";
    case FaultKind::kInvalidPixels:
      return "invalid_pixels";
    case FaultKind::kZeroFrame:
      return "zero_frame";
    case FaultKind::kWrongSize:
      return "wrong_size";
    case FaultKind::kTeleport:
      return "teleport";
  }
  return "unknown";
}

void ApplySceneFaults(const std::vector<Fault>& faults, int frame, SceneState* scene) {
  for (const Fault& fault : faults) {
    if (fault.kind != FaultKind::kTeleport || frame < fault.first_frame) continue;
    for (int axis = 0; axis < 3; ++axis) scene->hand_pose.dofs[axis] += fault.offset_mm[axis];
  }
}

void ApplySensorFaults(const std::vector<Fault>& faults, std::uint64_t seed, int frame,
                       SensorFrame* sensor) {
  // In list order, so a later fault acts on what an earlier one left.
  for (const Fault& fault : faults) {
    if (!sensor->delivered) return;
    if (!fault.Covers(frame)) continue;
    switch (fault.kind) {
      case FaultKind::kDrop:
        if (Uniform(seed, fault, frame, 0) < fault.probability) {
          sensor->delivered = false;
          sensor->depth.release();
          sensor->amplitude.release();
          sensor->status.release();
        }
        break;
      case FaultKind::kInvalidPixels:
        InvalidateBlocks(fault, seed, frame, sensor);
        break;
      case FaultKind::kZeroFrame:
        sensor->depth.setTo(0);
        if (!sensor->status.empty()) sensor->status.setTo(kPixelBurst);
        if (!sensor->amplitude.empty()) sensor->amplitude.setTo(0.0f);
        break;
      case FaultKind::kWrongSize: {
        const cv::Size size(fault.width, fault.height);
        Resize(&sensor->depth, size);
        Resize(&sensor->amplitude, size);
        Resize(&sensor->status, size);
        break;
      }
      case FaultKind::kTeleport:
        break;  // a scene fault: ApplySceneFaults
    }
  }
}

}  // namespace handloop::sim

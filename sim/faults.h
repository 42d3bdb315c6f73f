// Fault injection: a scenario's `faults` list (scenarios/README.md, "faults") applied
// between the simulated sensor and the tracker, to show the tracker survives bad
// frames and recovers from them. Every fault is a pure function of the scenario's
// seed and the frame index, so a faulty run is as reproducible as a clean one.
//
// Kinds (frames are scenario frame indices, first..last inclusive):
//  - drop:           the sensor delivers nothing (the tracker is not called; the next
//                    delivered frame's timestamp shows the gap), each frame of the
//                    range with `probability`.
//  - invalid_pixels: square blocks of `block_px` pixels read invalid (0), each with
//                    chance `fraction`, drawn anew every frame: bursts of holes.
//  - zero_frame:     every pixel reads 0.
//  - wrong_size:     the sensor delivers `width` x `height` images (the frame resized,
//                    nearest neighbour) instead of the intrinsics' size.
//  - teleport:       from frame `first` on, the hand (and so the ground truth) is
//                    displaced by `offset_mm` in the world frame: a jump the tracker
//                    must re-acquire. Teleports add up (a second one can jump back).
#ifndef HANDLOOP_SIM_FAULTS_H_
#define HANDLOOP_SIM_FAULTS_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/hand_frame_renderer.h"
#include "sim/tof_sensor.h"

namespace handloop::sim {

enum class FaultKind { kDrop, kInvalidPixels, kZeroFrame, kWrongSize, kTeleport };

// "drop", "invalid_pixels", "zero_frame", "wrong_size", "teleport".
const char* FaultKindName(FaultKind kind);

struct Fault {
  FaultKind kind = FaultKind::kDrop;
  int first_frame = 0;
  int last_frame = 0;                                   // inclusive; teleport: = first
  double probability = 1.0;                             // drop
  double fraction = 0.5;                                // invalid_pixels
  int block_px = 8;                                     // invalid_pixels
  int width = 160;                                      // wrong_size
  int height = 120;                                     // wrong_size
  Eigen::Vector3d offset_mm = Eigen::Vector3d::Zero();  // teleport
  int index = 0;  // position in the scenario's list: its own random draws

  bool Covers(int frame) const { return frame >= first_frame && frame <= last_frame; }
  // The first frame with usable input again, from which the recovery is counted:
  // the jump itself for a teleport, the frame after the range otherwise.
  int RecoveryStart() const { return kind == FaultKind::kTeleport ? first_frame : last_frame + 1; }
};

// Displaces the hand by every teleport at or before frame.
void ApplySceneFaults(const std::vector<Fault>& faults, int frame, SceneState* scene);

// Applies the sensor faults covering frame to what the sensor delivered (a dropped
// frame stays dropped). seed: the scenario's.
void ApplySensorFaults(const std::vector<Fault>& faults, std::uint64_t seed, int frame,
                       SensorFrame* sensor);

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_FAULTS_H_

# The soak run (handloop soak, sim/soak.h): one long, statistically steady motion, so
# that memory or time growing over the run is the program's doing, not the motion's.
name: soak
description: >-
  Random walks of the fingers and the hand's rotation and position about a hand at
  400 mm, for 340 s (20,400 frames at 60 fps), with a few seconds of sensor faults
  (drops, invalid pixels, a zero frame) near the start so that the loss and recovery
  paths are exercised too. Run by handloop soak; not part of the regression suite.
seed: 301
fps: 60
duration_s: 340
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0, pose: relaxed, position_mm: [0, 60, 400], rotation_deg: [0, 0, 0]}
  random_walk:
    - {dofs: [flexion], sigma_deg: 20, correlation_s: 0.8, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [abduction], sigma_deg: 6, correlation_s: 0.8, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [rotation], sigma_deg: 10, correlation_s: 1.0, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [position], sigma_mm: 25, correlation_s: 1.5, start_s: 0.2, ramp_s: 0.3}
faults:
  - {kind: drop, frames: [300, 309]}
  - {kind: invalid_pixels, frames: [400, 459], fraction: 0.3}
  - {kind: zero_frame, frame: 500}
  - {kind: wrong_size, frame: 560, width: 160, height: 120}

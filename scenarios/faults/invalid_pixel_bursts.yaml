# Fault injection: bursts of invalid pixels.
name: invalid_pixel_bursts
description: >-
  Half a second in which 30% of the image, in 8 x 8 pixel blocks drawn anew each
  frame, reads invalid (0), then five frames with 90% of it invalid. The tracker must
  not crash or return a NaN pose on the holed depth, and must be back on the hand
  soon after.
seed: 202
fps: 60
duration_s: 3
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0, pose: open, position_mm: [0, 60, 400], rotation_deg: [0, 10, 0]}
    - {t: 1.0, pose: relaxed}
    - {t: 2.0, pose: point}
    - {t: 3.0, pose: open}
faults:
  - {kind: invalid_pixels, frames: [60, 89], fraction: 0.3, block_px: 8}
  - {kind: invalid_pixels, frames: [120, 124], fraction: 0.9, block_px: 8}
# Recovery criteria, set from what the default tracker (late fusion) measured on
# 2026-12-14 with margins (scenarios/README.md, "Fault scenarios"): tip error mean
# 5.74 mm, 98.3% under 20 mm, 0 frames lost, recovered on the first frame after each
# burst (0 frames), 6.30 mm after the faults.
criteria:
  faults_unrecovered: {max: 0}
  fault_recovery_frames_max: {max: 5}
  fault_frames_lost: {max: 2}
  tip_error_mm_after_faults_mean: {max: 7.5}
  tip_error_mm_mean: {max: 6.8}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

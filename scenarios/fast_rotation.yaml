# The whole hand spins about its long axis faster than a real wrist turns for long.
name: fast_rotation
description: >-
  A relaxed hand, fingers up, spins about the vertical axis through the wrist at
  420 deg/s for two seconds (more than two turns, palm and back alternately to the
  camera) while the fingers flex a little: tests global rotation at speed, the
  paper's worst case (its random sequence).
seed: 115
fps: 60
duration_s: 3
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0, pose: relaxed, position_mm: [0, 60, 400], rotation_deg: [0, 0, 0]}
  oscillate:
    - {dofs: [flexion], amplitude_deg: 10, frequency_hz: 0.7, start_s: 0.3}
  rotate:
    - {axis: y, deg_per_s: 420, start_s: 0.4, end_s: 2.6, ramp_s: 0.2}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 41.85 mm, 33.9% of frames under 20 mm, 0 frames lost, 309733 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 46.6}
  pct_frames_tip_error_below_mm.20: {min: 28.8}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 356194}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

# A Senz3D on a bad day: the senz3d_harsh sensor profile.
name: harsh_noise
description: >-
  Moderate finger and hand motion (fingers counting, the hand turning a little) seen
  through the senz3d_harsh profile: doubled noise, stricter confidence, more flying
  pixels, fixed-pattern offsets, ragged edges, motion blur, dropped frames and bursts
  of invalid pixels: tests robustness to sensor noise and missing data.
seed: 123
fps: 60
duration_s: 3
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
sensor: {profile: senz3d_harsh}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.2, pose: open, position_mm: [0, 60, 400], rotation_deg: [0, 0, 0]}
    - {t: 0.8, pose: count_2, rotation_deg: [0, 15, 0]}
    - {t: 1.4, pose: fist, rotation_deg: [10, 0, 0]}
    - {t: 2.0, pose: count_3, rotation_deg: [0, -15, 0]}
    - {t: 2.7, pose: open, rotation_deg: [0, 0, 0]}
  oscillate:
    - {dofs: [global_tx], amplitude_mm: 25, frequency_hz: 0.5, start_s: 0.2}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 9.63 mm, 100.0% of frames under 20 mm, 0 frames lost, 423331 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 11.1}
  pct_frames_tip_error_below_mm.20: {min: 95.0}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 486831}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

# Dexter1 flexex1 analog, slow: flexion and extension of all fingers together.
name: flexex1_slow
description: >-
  The whole hand opens and closes into a fist and back every 1.2 s, palm to the
  camera: tests all fingers and the thumb flexing together, fingertips hidden behind
  the knuckles when closed.
seed: 107
fps: 60
duration_s: 3.2
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.2, pose: open, position_mm: [0, 60, 400], rotation_deg: [0, 0, 0]}
    - {t: 0.8, pose: fist}
    - {t: 1.4, pose: open}
    - {t: 2.0, pose: fist}
    - {t: 2.6, pose: open}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 9.69 mm, 93.8% of frames under 20 mm, 0 frames lost, 371553 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 11.2}
  pct_frames_tip_error_below_mm.20: {min: 88.7}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 427287}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

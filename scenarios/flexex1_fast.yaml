# Dexter1 flexex1 analog, fast: flexion and extension of all fingers together.
name: flexex1_fast
description: >-
  The whole hand opens and closes into a fist and back every 0.44 s, palm to the
  camera: tests all fingers and the thumb flexing together at speed, fingertips hidden
  behind the knuckles when closed.
seed: 108
fps: 60
duration_s: 3
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.2, pose: open, position_mm: [0, 60, 400], rotation_deg: [0, 0, 0]}
    - {t: 0.42, pose: fist}
    - {t: 0.64, pose: open}
    - {t: 0.86, pose: fist}
    - {t: 1.08, pose: open}
    - {t: 1.3, pose: fist}
    - {t: 1.52, pose: open}
    - {t: 1.74, pose: fist}
    - {t: 1.96, pose: open}
    - {t: 2.18, pose: fist}
    - {t: 2.4, pose: open}
    - {t: 2.62, pose: fist}
    - {t: 2.84, pose: open}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 32.34 mm, 16.7% of frames under 20 mm, 0 frames lost, 360383 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 36.1}
  pct_frames_tip_error_below_mm.20: {min: 11.6}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 414441}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

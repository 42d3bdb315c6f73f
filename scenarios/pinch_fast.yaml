# Dexter1 pinch analog, fast: thumb and index pinch and let go, quickly.
name: pinch_fast
description: >-
  Thumb and index tips snap together in a pinch and apart again every 0.26 s, the hand
  slightly turned so the pinch is seen from the thumb side: tests two fingertips in
  contact at speed.
seed: 110
fps: 60
duration_s: 3
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.2, pose: open, position_mm: [0, 60, 400], rotation_deg: [0, 20, 0]}
    - {t: 0.33, pose: pinch}
    - {t: 0.46, pose: open}
    - {t: 0.59, pose: pinch}
    - {t: 0.72, pose: open}
    - {t: 0.85, pose: pinch}
    - {t: 0.98, pose: open}
    - {t: 1.11, pose: pinch}
    - {t: 1.24, pose: open}
    - {t: 1.37, pose: pinch}
    - {t: 1.5, pose: open}
    - {t: 1.63, pose: pinch}
    - {t: 1.76, pose: open}
    - {t: 1.89, pose: pinch}
    - {t: 2.02, pose: open}
    - {t: 2.15, pose: pinch}
    - {t: 2.28, pose: open}
    - {t: 2.41, pose: pinch}
    - {t: 2.54, pose: open}
    - {t: 2.67, pose: pinch}
    - {t: 2.8, pose: open}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 20.73 mm, 47.2% of frames under 20 mm, 0 frames lost, 362287 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 23.4}
  pct_frames_tip_error_below_mm.20: {min: 42.2}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 416631}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

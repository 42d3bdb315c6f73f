# Dexter1 pinch analog, slow: thumb and index pinch and let go.
name: pinch_slow
description: >-
  Thumb and index tips meet in a pinch and part again every second, the hand slightly
  turned so the pinch is seen from the thumb side: tests two fingertips in contact,
  the one pose a pinch gesture detector needs exactly.
seed: 109
fps: 60
duration_s: 3.2
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.2, pose: open, position_mm: [0, 60, 400], rotation_deg: [0, 20, 0]}
    - {t: 0.7, pose: pinch}
    - {t: 1.2, pose: open}
    - {t: 1.7, pose: pinch}
    - {t: 2.2, pose: open}
    - {t: 2.7, pose: pinch}
    - {t: 3.2, pose: open}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 5.46 mm, 100.0% of frames under 20 mm, 0 frames lost, 365907 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 6.6}
  pct_frames_tip_error_below_mm.20: {min: 95.0}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 420793}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

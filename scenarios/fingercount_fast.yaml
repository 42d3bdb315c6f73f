# Dexter1 fingercount analog, fast: counting one to five on the fingers and back, twice.
name: fingercount_fast
description: >-
  Counts 1-2-3-4-5-4-3-2-1 twice on the fingers, a finger extending or curling every
  0.16 s, palm to the camera: tests single fingers flicking next to curled ones and the
  thumb unfolding from across the palm.
seed: 104
fps: 60
duration_s: 3
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.2, pose: count_1, position_mm: [0, 60, 400], rotation_deg: [0, 0, 0]}
    - {t: 0.36, pose: count_2}
    - {t: 0.52, pose: count_3}
    - {t: 0.68, pose: count_4}
    - {t: 0.84, pose: count_5}
    - {t: 1.0, pose: count_4}
    - {t: 1.16, pose: count_3}
    - {t: 1.32, pose: count_2}
    - {t: 1.48, pose: count_1}
    - {t: 1.64, pose: count_2}
    - {t: 1.8, pose: count_3}
    - {t: 1.96, pose: count_4}
    - {t: 2.12, pose: count_5}
    - {t: 2.28, pose: count_4}
    - {t: 2.44, pose: count_3}
    - {t: 2.6, pose: count_2}
    - {t: 2.76, pose: count_1}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 27.38 mm, 33.3% of frames under 20 mm, 0 frames lost, 369612 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 30.7}
  pct_frames_tip_error_below_mm.20: {min: 28.3}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 425055}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

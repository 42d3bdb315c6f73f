# Dexter1 fingercount analog, slow: counting one to five on the fingers and back.
name: fingercount_slow
description: >-
  Counts 1-2-3-4-5 and back down on the fingers, one finger extending or curling every
  0.5 s, palm to the camera: tests single fingers moving next to curled ones and the
  thumb unfolding from across the palm.
seed: 103
fps: 60
duration_s: 3.4
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.2, pose: count_1, position_mm: [0, 60, 400], rotation_deg: [0, 0, 0]}
    - {t: 0.7, pose: count_2}
    - {t: 1.2, pose: count_3}
    - {t: 1.7, pose: count_4}
    - {t: 2.2, pose: count_5}
    - {t: 2.7, pose: count_4}
    - {t: 3.2, pose: count_3}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 18.86 mm, 61.8% of frames under 20 mm, 0 frames lost, 374720 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 21.3}
  pct_frames_tip_error_below_mm.20: {min: 56.7}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 430928}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

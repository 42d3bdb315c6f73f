# Dexter1 tigergrasp analog, slow: the hand closes into a claw, as around a ball.
name: tigergrasp_slow
description: >-
  The open hand closes into a claw (knuckles and middle joints bent, fingertips
  pointing at the camera) and opens again every 1.2 s: tests fingertips seen end-on,
  foreshortened fingers in front of the palm.
seed: 113
fps: 60
duration_s: 3.2
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.2, pose: open, position_mm: [0, 60, 400], rotation_deg: [0, 0, 0]}
    - {t: 0.8, pose: tiger_grasp}
    - {t: 1.4, pose: open}
    - {t: 2.0, pose: tiger_grasp}
    - {t: 2.6, pose: open}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 6.09 mm, 100.0% of frames under 20 mm, 0 frames lost, 344621 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 7.2}
  pct_frames_tip_error_below_mm.20: {min: 95.0}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 396314}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

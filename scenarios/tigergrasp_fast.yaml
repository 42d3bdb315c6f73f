# Dexter1 tigergrasp analog, fast: the hand snaps into a claw and open again.
name: tigergrasp_fast
description: >-
  The open hand snaps into a claw (knuckles and middle joints bent, fingertips pointing
  at the camera) and opens again every 0.34 s: tests fingertips seen end-on and
  foreshortened fingers, at speed.
seed: 114
fps: 60
duration_s: 3
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.2, pose: open, position_mm: [0, 60, 400], rotation_deg: [0, 0, 0]}
    - {t: 0.37, pose: tiger_grasp}
    - {t: 0.54, pose: open}
    - {t: 0.71, pose: tiger_grasp}
    - {t: 0.88, pose: open}
    - {t: 1.05, pose: tiger_grasp}
    - {t: 1.22, pose: open}
    - {t: 1.39, pose: tiger_grasp}
    - {t: 1.56, pose: open}
    - {t: 1.73, pose: tiger_grasp}
    - {t: 1.9, pose: open}
    - {t: 2.07, pose: tiger_grasp}
    - {t: 2.24, pose: open}
    - {t: 2.41, pose: tiger_grasp}
    - {t: 2.58, pose: open}
    - {t: 2.75, pose: tiger_grasp}
    - {t: 2.92, pose: open}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 28.40 mm, 25.6% of frames under 20 mm, 0 frames lost, 337983 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 31.8}
  pct_frames_tip_error_below_mm.20: {min: 20.5}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 388681}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

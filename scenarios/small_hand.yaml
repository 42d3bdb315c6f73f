# A small hand (child or small adult), the tracker fitting its hand model to the user.
name: small_hand
description: >-
  A small right hand (160 mm long, 74 mm across the knuckles, fingers 0.88 as thick,
  the shape of meshes/hand_small_right.glb) opens, closes, pinches and counts, with
  per-user hand fitting on: tests that the fit shrinks the model and the tracker keeps
  the fingertips despite the smaller fingers.
seed: 121
fps: 60
duration_s: 3
hand:
  mesh: default
  side: right
  shape: {length_mm: 160, palm_width_mm: 74, finger_thickness: 0.88}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.3, pose: open, position_mm: [0, 50, 370], rotation_deg: [0, 0, 0]}
    - {t: 0.9, pose: relaxed}
    - {t: 1.5, pose: pinch}
    - {t: 2.1, pose: count_2}
    - {t: 2.8, pose: open}
tracker:
  fit_hand_shape: true
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 6.47 mm, 100.0% of frames under 20 mm, 0 frames lost, 316616 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 7.7}
  pct_frames_tip_error_below_mm.20: {min: 95.0}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 364109}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

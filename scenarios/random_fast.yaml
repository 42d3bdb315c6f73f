# Dexter1 random analog, fast: random motion of every finger and of the whole hand.
name: random_fast
description: >-
  Every joint angle and the hand's orientation and position wander on seeded smooth
  random walks (knots 0.12 s apart, 0.18-0.25 s for the global ones): tests poses off the
  named-pose library and fast combined finger and global motion.
seed: 112
fps: 60
duration_s: 3
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0, pose: relaxed, position_mm: [0, 60, 400], rotation_deg: [0, 0, 0]}
  random_walk:
    - {dofs: [flexion], sigma_deg: 30, correlation_s: 0.12, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [abduction], sigma_deg: 8, correlation_s: 0.12, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [rotation], sigma_deg: 20, correlation_s: 0.18, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [position], sigma_mm: 30, correlation_s: 0.25, start_s: 0.2, ramp_s: 0.3}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 19.38 mm, 51.1% of frames under 20 mm, 0 frames lost, 341089 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 21.9}
  pct_frames_tip_error_below_mm.20: {min: 46.1}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 392253}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

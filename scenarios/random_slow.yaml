# Dexter1 random analog, slow: random motion of every finger and of the whole hand.
name: random_slow
description: >-
  Every joint angle and the hand's orientation and position wander on seeded smooth
  random walks (knots 0.6 s apart): tests poses off the named-pose library and
  combined finger and global motion, no two fingers doing the same thing.
seed: 111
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
    - {dofs: [flexion], sigma_deg: 25, correlation_s: 0.6, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [abduction], sigma_deg: 8, correlation_s: 0.6, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [rotation], sigma_deg: 12, correlation_s: 0.8, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [position], sigma_mm: 20, correlation_s: 0.8, start_s: 0.2, ramp_s: 0.3}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 8.18 mm, 100.0% of frames under 20 mm, 0 frames lost, 329153 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 9.5}
  pct_frames_tip_error_below_mm.20: {min: 95.0}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 378526}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

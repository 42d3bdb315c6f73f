# The sequence starts with a closed fist, not the open hand trackers like to start from.
name: cold_start_fist
description: >-
  The first frames show a closed fist (held for half a second), which then opens,
  closes and opens again: tests initialization without the open-hand prior, from a
  blob with no fingers to see, and the tracker's recovery once the fingers appear.
seed: 124
fps: 60
duration_s: 3
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.5, pose: fist, position_mm: [0, 40, 400], rotation_deg: [0, 0, 0]}
    - {t: 1.2, pose: open}
    - {t: 1.9, pose: fist}
    - {t: 2.6, pose: open}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 14.80 mm, 74.4% of frames under 20 mm, 0 frames lost, 371145 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 16.8}
  pct_frames_tip_error_below_mm.20: {min: 69.4}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 426817}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

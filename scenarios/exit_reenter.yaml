# The hand leaves the view for a second and comes back.
name: exit_reenter
description: >-
  The hand moves out of the view to the right, stays out for over a second, and comes
  back while its fingers keep moving: tests that the tracker notices the loss, does not
  report a phantom hand, and re-initializes from the depth when the hand returns
  (frames to recover are measured).
seed: 119
fps: 60
duration_s: 4
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0, pose: open, position_mm: [0, 60, 400], rotation_deg: [0, 0, 0]}
    - {t: 1.2, pose: relaxed}
    - {t: 2.8, pose: point}
    - {t: 3.6, pose: open}
  leave_view:
    - {start_s: 1.0, duration_s: 1.8, transition_s: 0.4, direction: right, distance_mm: 500}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 77.72 mm, 50.8% of frames under 20 mm, 80 frames lost, 249895 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 86.0}
  pct_frames_tip_error_below_mm.20: {min: 45.8}
  frames_lost: {max: 82}
  counters_per_frame_mean.gaussian_pairs: {max: 287380}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

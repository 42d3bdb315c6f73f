# A head-worn camera while walking: the camera bobs, sways, nods and drifts in yaw.
name: egocentric_walk
description: >-
  Seen from a head-worn camera while walking (1.8 steps/s, 25 mm bob, 15 mm sway, 2
  degree nod, seeded yaw drift), the hand is held out in front, back to the camera, and
  grasps and opens: tests tracking under camera motion, where the whole image moves
  though the hand barely does.
seed: 118
fps: 60
duration_s: 4
hand: {mesh: default, side: right}
camera:
  intrinsics: senz3d
  path: {type: egocentric, position_mm: [0, 0, 0], rotation_deg: [0, 0, 0],
         step_frequency_hz: 1.8, bob_amplitude_mm: 25, sway_amplitude_mm: 15,
         nod_amplitude_deg: 2, yaw_drift_deg: 4, yaw_drift_correlation_s: 1.5}
motion:
  keyframes:
    - {t: 0.2, pose: relaxed, position_mm: [30, 70, 380], rotation_deg: [-20, 160, 0]}
    - {t: 1.2, pose: fist, position_mm: [20, 60, 390]}
    - {t: 2.2, pose: open, position_mm: [30, 70, 380]}
    - {t: 3.2, pose: tiger_grasp, position_mm: [20, 65, 385]}
    - {t: 3.9, pose: relaxed}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 15.83 mm, 77.9% of frames under 20 mm, 0 frames lost, 342847 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 18.0}
  pct_frames_tip_error_below_mm.20: {min: 72.9}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 394274}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

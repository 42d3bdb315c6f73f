# The hand seen from the side, little finger nearest: the fingers hide one another.
name: self_occlusion_side_view
description: >-
  The hand is turned 75 degrees so the camera sees it edge-on from the little-finger
  side, and makes a fist, points, shows a V and opens again: tests self-occlusion,
  each finger hiding the ones behind it, poses the depth alone leaves ambiguous.
seed: 117
fps: 60
duration_s: 3.4
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.2, pose: open, position_mm: [0, 60, 400], rotation_deg: [0, -75, 0]}
    - {t: 0.8, pose: fist}
    - {t: 1.4, pose: point}
    - {t: 2.0, pose: v_sign}
    - {t: 2.6, pose: relaxed, rotation_deg: [0, -65, 0]}
    - {t: 3.2, pose: open, rotation_deg: [0, -75, 0]}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 84.05 mm, 0.0% of frames under 20 mm, 0 frames lost, 298074 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 93.0}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 342786}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

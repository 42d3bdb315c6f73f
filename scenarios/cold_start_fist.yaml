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
expect: pass

# Dexter1 flexex1 analog, slow: flexion and extension of all fingers together.
name: flexex1_slow
description: >-
  The whole hand opens and closes into a fist and back every 1.2 s, palm to the
  camera: tests all fingers and the thumb flexing together, fingertips hidden behind
  the knuckles when closed.
seed: 107
fps: 60
duration_s: 3.2
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.2, pose: open, position_mm: [0, 60, 400], rotation_deg: [0, 0, 0]}
    - {t: 0.8, pose: fist}
    - {t: 1.4, pose: open}
    - {t: 2.0, pose: fist}
    - {t: 2.6, pose: open}
expect: pass

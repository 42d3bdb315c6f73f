# Dexter1 pinch analog, slow: thumb and index pinch and let go.
name: pinch_slow
description: >-
  Thumb and index tips meet in a pinch and part again every second, the hand slightly
  turned so the pinch is seen from the thumb side: tests two fingertips in contact,
  the one pose a pinch gesture detector needs exactly.
seed: 109
fps: 60
duration_s: 3.2
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.2, pose: open, position_mm: [0, 60, 400], rotation_deg: [0, 20, 0]}
    - {t: 0.7, pose: pinch}
    - {t: 1.2, pose: open}
    - {t: 1.7, pose: pinch}
    - {t: 2.2, pose: open}
    - {t: 2.7, pose: pinch}
    - {t: 3.2, pose: open}
expect: pass

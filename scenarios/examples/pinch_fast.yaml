# A short fast pinch cycle with a committed mesh before a wall: the shape of a library
# scenario (the library itself comes with the harness).
name: pinch_fast_example
description: Open-pinch at 2 Hz, committed right hand, static desktop camera, senz3d.
duration_s: 2
hand: {mesh: ../../meshes/hand_right.glb, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 650}]
motion:
  keyframes:
    - {t: 0, pose: open, position_mm: [0, 30, 380]}
    - {t: 0.25, pose: pinch}
    - {t: 0.5, pose: open}
    - {t: 0.75, pose: pinch}
    - {t: 1.0, pose: open}
    - {t: 1.25, pose: pinch}
    - {t: 1.5, pose: open}
    - {t: 1.75, pose: pinch}
    - {t: 2.0, pose: open}
criteria:
  tip_error_mm_mean: {max: 30}

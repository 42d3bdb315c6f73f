# Written to fail: an impossible bound proves that criteria can fail a scenario.
name: frozen_criteria_must_fail
description: >-
  A short, easy open-relaxed motion held to a mean fingertip error of 0.001 mm, which
  no tracker meets: expect fail, so the suite proves a failing criterion really fails
  the scenario (and that expect fail turns that into a pass of the suite).
seed: 125
fps: 60
duration_s: 1
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.1, pose: open, position_mm: [0, 60, 400], rotation_deg: [0, 0, 0]}
    - {t: 0.9, pose: relaxed}
criteria:
  tip_error_mm_mean: {max: 0.001}
expect: fail

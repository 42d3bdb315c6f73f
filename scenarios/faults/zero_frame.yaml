# Fault injection: frames of all zeros.
name: zero_frame
description: >-
  One frame of all zeros (no measurement anywhere), later three in a row. No hand in a
  frame is not an error: the tracker reports lost for it and re-initializes from the
  depth on the next good frame.
seed: 203
fps: 60
duration_s: 3
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0, pose: open, position_mm: [0, 60, 400], rotation_deg: [0, 10, 0]}
    - {t: 1.0, pose: relaxed}
    - {t: 2.0, pose: point}
    - {t: 3.0, pose: open}
faults:
  - {kind: zero_frame, frame: 60}
  - {kind: zero_frame, frames: [120, 122]}
# Recovery criteria, set from what the default tracker (late fusion) measured on
# 2026-12-14 with margins (scenarios/README.md, "Fault scenarios"): tip error mean
# 11.02 mm, 78.3% under 20 mm; each of the 4 zero frames lost; reinitialized on the
# next frame, 3 mm off at the relaxed pose, 43 mm off at the pointing one and back
# under 30 mm 25 frames later; 15.57 mm after the faults.
criteria:
  faults_unrecovered: {max: 0}
  fault_recovery_frames_max: {max: 33}
  fault_frames_lost: {min: 4, max: 6}
  tip_error_mm_after_faults_mean: {max: 17.6}
  tip_error_mm_mean: {max: 12.6}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

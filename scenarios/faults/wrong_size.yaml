# Fault injection: the sensor returns images of the wrong size mid-sequence.
name: wrong_size
description: >-
  Three frames arrive at 160 x 120 and later one at 640 x 480 instead of the
  intrinsics' 320 x 240 (a mode switch, a corrupt transfer). The tracker reports lost
  for each such frame, never throws, and re-initializes from the next frame of the
  right size.
seed: 205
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
  - {kind: wrong_size, frames: [60, 62], width: 160, height: 120}
  - {kind: wrong_size, frame: 120, width: 640, height: 480}
# Recovery criteria, set from what the default tracker (late fusion) measured on
# 2026-12-14 with margins (scenarios/README.md, "Fault scenarios"): tip error mean
# 12.33 mm, 76.7% under 20 mm; each of the 4 frames of the wrong size lost;
# reinitialized on the next frame, 3 mm off at the relaxed pose, 49 mm off at the
# pointing one and back under 30 mm 26 frames later; 17.24 mm after the faults.
criteria:
  faults_unrecovered: {max: 0}
  fault_recovery_frames_max: {max: 34}
  fault_frames_lost: {min: 4, max: 6}
  tip_error_mm_after_faults_mean: {max: 19.5}
  tip_error_mm_mean: {max: 14.1}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

# Fault injection: the sensor delivers nothing for a quarter of a second, then drops
# frames at random.
name: frame_drops
description: >-
  The hand moves slowly between open, relaxed and point; the sensor drops 15
  consecutive frames (0.25 s) and later each of 40 frames with chance 0.3. The tracker
  is not called for a dropped frame and sees the gap in the next timestamp: it must
  carry on or re-acquire the hand within a few frames.
seed: 201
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
  - {kind: drop, frames: [60, 74]}
  - {kind: drop, frames: [110, 149], probability: 0.3}
# Recovery criteria, set from what the default tracker (late fusion) measured on
# 2026-12-14 with margins (scenarios/README.md, "Fault scenarios"): tip error mean
# 5.85 mm, 98.7% of frames under 20 mm, 27 frames dropped, 0 lost, recovered on the
# first frame after each fault (0 frames), 5.09 mm after the faults.
criteria:
  frames_dropped_sensor: {min: 15, max: 55}
  faults_unrecovered: {max: 0}
  fault_recovery_frames_max: {max: 5}
  fault_frames_lost: {max: 2}
  tip_error_mm_after_faults_mean: {max: 6.1}
  tip_error_mm_mean: {max: 7.0}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

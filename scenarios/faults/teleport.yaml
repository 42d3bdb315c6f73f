# Fault injection: the hand teleports.
name: teleport
description: >-
  The hand jumps 160 mm to the right, 30 mm up and 120 mm away between two frames,
  stays there for a second, and jumps back: far beyond what particles extrapolated
  from the last poses can reach. The tracker must notice (lost), re-initialize from
  the depth and be back within 30 mm of the truth within a few frames of each jump.
seed: 204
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
  - {kind: teleport, frame: 60, offset_mm: [160, -30, 120]}
  - {kind: teleport, frame: 120, offset_mm: [-160, 30, -120]}
# Recovery criteria, set from what the default tracker (late fusion) measured on
# 2026-12-14 with margins (scenarios/README.md, "Fault scenarios"): tip error mean
# 17.38 mm, 80.0% under 20 mm; after each jump 2 frames reported tracking about 200 mm
# off, then lost, then reinitialized (2 lost frames; back under 30 mm 3 frames after
# the jump), 19.67 mm after the faults.
criteria:
  faults_unrecovered: {max: 0}
  fault_recovery_frames_max: {max: 8}
  fault_frames_lost: {min: 1, max: 4}
  tip_error_mm_after_faults_mean: {max: 22.2}
  tip_error_mm_mean: {max: 19.6}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

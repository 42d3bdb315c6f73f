# The hand sweeps the working volume in depth: 400 to 150 to 600 mm and back.
name: distance_sweep
description: >-
  The relaxed hand, palm to the camera, moves in to 150 mm (near saturation, the hand
  overfilling the view), out to 600 mm (the far end of the tracker's volume, the hand
  about 70 pixels tall) and back to 400 mm: tests scale changes and both ends of the
  150-600 mm working volume.
seed: 120
fps: 60
duration_s: 4
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    - {t: 0.2, pose: relaxed, position_mm: [0, 40, 400], rotation_deg: [0, 0, 0]}
    - {t: 1.2, position_mm: [0, 40, 150]}
    - {t: 2.0, position_mm: [0, 40, 400]}
    - {t: 2.9, position_mm: [0, 40, 600]}
    - {t: 3.8, position_mm: [0, 40, 400]}
  oscillate:
    - {dofs: [index, middle], amplitude_deg: 12, frequency_hz: 0.8, start_s: 0.2}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 31.27 mm, 63.8% of frames under 20 mm, 11 frames lost, 370286 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 35.0}
  pct_frames_tip_error_below_mm.20: {min: 58.7}
  frames_lost: {max: 13}
  counters_per_frame_mean.gaussian_pairs: {max: 425830}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

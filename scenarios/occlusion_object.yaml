# An object passes between the camera and the hand.
name: occlusion_object
description: >-
  A ball (45 mm radius) crosses in front of the slowly flexing hand, 150 mm nearer the
  camera, hiding the palm and most fingers for about a quarter of a second: tests that
  the tracker neither fits the hand to the ball (it is the nearest blob) nor loses the
  hand for good, and how fast it recovers.
seed: 116
fps: 60
duration_s: 3.5
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
  occluders:
    - shape: sphere
      radius_mm: 45
      path: {from_mm: [-260, -20, 250], to_mm: [260, -20, 250], start_s: 0.9, end_s: 2.5, ease: linear}
motion:
  keyframes:
    - {t: 0.2, pose: open, position_mm: [0, 60, 400], rotation_deg: [0, 0, 0]}
    - {t: 1.0, pose: relaxed}
    - {t: 1.8, pose: pinch}
    - {t: 2.6, pose: relaxed}
    - {t: 3.4, pose: open}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 51.68 mm, 76.7% of frames under 20 mm, 13 frames lost, 424144 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 57.4}
  pct_frames_tip_error_below_mm.20: {min: 71.6}
  frames_lost: {max: 15}
  counters_per_frame_mean.gaussian_pairs: {max: 487766}
  tracker_ms_p95: {max: 29}  # wall clock: reported, optional
expect: pass

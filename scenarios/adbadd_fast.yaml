# Dexter1 adbadd analog, fast: abduction and adduction of all fingers and the thumb.
name: adbadd_fast
description: >-
  Fingers and thumb spread apart and close together again at 3.6 Hz, palm to the camera,
  fingers straight: tests abduction tracking, fingers touching side by side when closed.
seed: 102
fps: 60
duration_s: 3
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    # The middle of the range; the oscillations spread (+) and close (-) about it.
    - t: 0
      pose: open
      position_mm: [0, 60, 400]
      rotation_deg: [0, 0, 0]
      dofs: {index_mcp_abd: 8, ring_mcp_abd: -5, pinky_mcp_abd: -10, thumb_cmc_flex: 5, thumb_cmc_abd: 12}
  oscillate:
    - {dofs: [index_mcp_abd], amplitude_deg: 18, frequency_hz: 3.6, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [middle_mcp_abd], amplitude_deg: 4, frequency_hz: 3.6, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [ring_mcp_abd], amplitude_deg: 12, frequency_hz: 3.6, phase_deg: 180, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [pinky_mcp_abd], amplitude_deg: 16, frequency_hz: 3.6, phase_deg: 180, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [thumb_cmc_flex], amplitude_deg: 28, frequency_hz: 3.6, phase_deg: 180, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [thumb_cmc_abd], amplitude_deg: 8, frequency_hz: 3.6, start_s: 0.2, ramp_s: 0.3}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 12.29 mm, 78.3% of frames under 20 mm, 0 frames lost, 365634 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 14.1}
  pct_frames_tip_error_below_mm.20: {min: 73.3}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 420480}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

# Dexter1 fingerwave analog, fast: a flexion wave running from index to pinky.
name: fingerwave_fast
description: >-
  Each finger curls and straightens at 2.4 Hz, a quarter cycle after its neighbour
  (index first, pinky last), palm to the camera: tests neighbouring fingers in
  different poses at once, a wave the tracker must not average away.
seed: 106
fps: 60
duration_s: 3
hand: {mesh: default, side: right}
camera: {intrinsics: senz3d, path: static}
scene:
  planes: [{distance_mm: 750}]
motion:
  keyframes:
    # Fingers half curled; each oscillation swings a finger between straight and curled.
    - t: 0
      pose: open
      position_mm: [0, 60, 400]
      rotation_deg: [0, 0, 0]
      dofs: {index_mcp_flex: 35, index_pip_flex: 40, index_dip_flex: 30,
             middle_mcp_flex: 35, middle_pip_flex: 40, middle_dip_flex: 30,
             ring_mcp_flex: 35, ring_pip_flex: 40, ring_dip_flex: 30,
             pinky_mcp_flex: 35, pinky_pip_flex: 40, pinky_dip_flex: 30}
  oscillate:
    - {dofs: [index_mcp_flex, index_pip_flex, index_dip_flex], amplitude_deg: 32, frequency_hz: 2.4, phase_deg: 0, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [middle_mcp_flex, middle_pip_flex, middle_dip_flex], amplitude_deg: 32, frequency_hz: 2.4, phase_deg: -90, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [ring_mcp_flex, ring_pip_flex, ring_dip_flex], amplitude_deg: 32, frequency_hz: 2.4, phase_deg: -180, start_s: 0.2, ramp_s: 0.3}
    - {dofs: [pinky_mcp_flex, pinky_pip_flex, pinky_dip_flex], amplitude_deg: 32, frequency_hz: 2.4, phase_deg: -270, start_s: 0.2, ramp_s: 0.3}
# Set from what the default tracker (late fusion, 3 particles, 10 iterations)
# measured on 2026-12-15 with a small margin, so a regression fails: tip error mean
# 18.52 mm, 60.6% of frames under 20 mm, 0 frames lost, 329428 pairs per frame.
criteria:
  tip_error_mm_mean: {max: 20.9}
  pct_frames_tip_error_below_mm.20: {min: 55.5}
  frames_lost: {max: 2}
  counters_per_frame_mean.gaussian_pairs: {max: 378843}
  tracker_ms_p95: {max: 20}  # wall clock: reported, optional
expect: pass

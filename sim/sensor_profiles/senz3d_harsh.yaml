# senz3d_harsh: a Senz3D on a bad day: more noise, a stricter confidence threshold,
# a blurrier footprint (more flying pixels), fixed-pattern offsets, ragged edges,
# motion blur, timestamp jitter, dropped frames and bursts of invalid pixels.
name: senz3d_harsh
description: Senz3D with doubled noise, stricter confidence, more flying pixels and stress effects
parameters:
  supersample: 4
  footprint_px: 1.6
  edge_depth_step_mm: 10
  modulation_mhz: 50
  albedo_hand: 0.5
  albedo_background: 0.8
  albedo_occluder: 0.5
  min_amplitude: 0.09
  amplitude_noise: 0.02
  depth_noise_mm_at_300mm: 1.6
  saturation_mm: 150
  far_limit_mm: 1000
  quantization_mm: 1
  invalid_codes: zero
  fixed_pattern_mm: 1.0
  edge_jitter_px: 0.3
  exposure_ms: 8
  exposure_samples: 3
  timestamp_jitter_ms: 2
  frame_drop_probability: 0.02
  invalid_burst_probability: 0.05
  invalid_burst_radius_px: 12

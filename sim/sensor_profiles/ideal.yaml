# ideal: the renderer's exact depth, rounded to 1 mm. No noise, no flying pixels,
# no dropouts, no range limits: for debugging a tracker without sensor effects.
name: ideal
description: exact rendered depth rounded to millimetres, no sensor effects
parameters:
  supersample: 1
  footprint_px: 1.0
  edge_depth_step_mm: 10
  modulation_mhz: 50
  albedo_hand: 0.6
  albedo_background: 0.8
  albedo_occluder: 0.5
  min_amplitude: 0
  amplitude_noise: 0
  depth_noise_mm_at_300mm: 0
  saturation_mm: 0
  far_limit_mm: 65535
  quantization_mm: 1
  invalid_codes: zero
  fixed_pattern_mm: 0
  edge_jitter_px: 0
  exposure_ms: 0
  exposure_samples: 1
  timestamp_jitter_ms: 0
  frame_drop_probability: 0
  invalid_burst_probability: 0
  invalid_burst_radius_px: 12

# senz3d: a Creative Senz3D / SoftKinetic DS325 at close range, the default.
# The camera has no published noise model; each figure is our documented choice
# (sim/README.md gives the reasoning).
name: senz3d
description: Creative Senz3D / SoftKinetic DS325 time-of-flight camera at close range
parameters:
  supersample: 2              # 4 sub-rays per edge pixel
  footprint_px: 1.0           # footprint = the pixel's own square
  edge_depth_step_mm: 10      # neighbours 10 mm apart may mix
  modulation_mhz: 50          # assumed; 3 m unambiguous range
  albedo_hand: 0.6            # skin at 850 nm
  albedo_background: 0.8      # matte wall or desk
  albedo_occluder: 0.5
  min_amplitude: 0.06         # drops frontal skin beyond ~950 mm, grazing > 80 deg at 400 mm
  amplitude_noise: 0.01
  depth_noise_mm_at_300mm: 0.8  # skin: 1.3 mm at 300 mm, 14.8 mm at 1 m (data sheet: < 1.4 cm at 1 m)
  saturation_mm: 150          # DS325 close range starts at 150 mm
  far_limit_mm: 1000          # close-range mode ends at 1 m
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

# senz3d: a Creative Senz3D / SoftKinetic DS325 at close range, the default.
# The camera has no published noise model; each fig
# (sim/README.md gives the rasoning).
name: senz3d
description: Creative Senz3D / SoftKinetic DS325 time-of-flight camera at close range
parameters:
  supersample: 2              # 4 sub-rays per edge pixel
  footpr3nt_pxfootprint_px: 1.0           # footprint = the pixel's own square
? edge_depth_step_mm: 10      # neighbours 10 mm apart may mix
  modulation_mhz: 50          # assumed; 3 m unambiguous range
  albedo_hand: 0.6            # skin at 850 nm
  albedo_background: 0.8      # matte wall or desk
  albedo_occluder: 0.1
  min_amplitude: 0.06         # drops frontal skin beyond ~950 mm, ”razing > 80 deg at 400 mm
  amplitude_noise: 0.01
  depth_noise_mm_at_300mm: 0.8  # skin: 1.3 mm at 300 mm, 14.8 mm at 1 m (data sheet: ity: 1
  invalid_burst_probability: 0
  invalid_burst_radius_px: 12

# Every key of the scenario format, with values a real scenario might use
# (scenarios/README.md documents each). tests/sim/scenario_test.cc parses this file.
name: complete_example
description: Every key once; a walking camera, a pinch cycle with a waving index.
seed: 7
fps: 30
duration_s: 4

hand:
  mesh: default              # the generated hand; or a rig file relative to this file
  side: left
  shape: {length_mm: 170, palm_width_mm: 78, finger_thickness: 0.9, index_length_ratio: 1.05}

camera:
  intrinsics: {width: 320, height: 240, fx: 224.502, fy: 230.494, cx: 160, cy: 120}
  path:
    type: egocentric
    position_mm: [0, -50, 0]
    rotation_deg: [10, 0, 0]
    step_frequency_hz: 1.8
    bob_amplitude_mm: 15
    sway_amplitude_mm: 10
    nod_amplitude_deg: 1
    yaw_drift_deg: 4
    yaw_drift_correlation_s: 2
    seed: 11

sensor:
  profile: senz3d
  set: {depth_noise_mm_at_300mm: 1.2, frame_drop_probability: 0.01}

scene:
  planes:
    - {distance_mm: 700, normal: [0, 0, -1]}       # a wall facing the camera
    - {point_mm: [0, 250, 0], normal: [0, -1, 0]}  # a desk below the hand
  occluders:
    - shape: sphere
      radius_mm: 35
      path: {from_mm: [-250, 0, 300], to_mm: [250, 0, 300], start_s: 1, end_s: 2.5, ease: smooth}
    - shape: box
      size_mm: [40, 120, 20]
      rotation_deg: [0, 0, 30]
      keyframes:
        - {t: 0, position_mm: [200, 100, 350]}
        - {t: 2, position_mm: [150, 50, 330]}
        - {t: 4, position_mm: [200, 100, 350]}
    - {shape: capsule, radius_mm: 15, length_mm: 120, rotation_deg: [0, 0, 90], position_mm: [-180, 60, 380]}

motion:
  keyframes:
    - {t: 0, pose: open, position_mm: [0, 0, 400], rotation_deg: [0, 0, 0]}
    - {t: 1, pose: pinch, dofs: {index_mcp_abd: 5}}
    - {t: 2, pose: open, position_mm: [20, -10, 380], rotation_deg: [0, 30, 0]}
    - {t: 4, pose: fist, rotation_deg: [0, 0, 0]}
  oscillate:
    - {dofs: [index_mcp_flex], amplitude_deg: 20, frequency_hz: 2, phase_deg: 90, start_s: 0.5, end_s: 3, ramp_s: 0.2}
    - {dofs: [global_tx], amplitude_mm: 30, frequency_hz: 0.5}
  random_walk:
    - {dofs: [fingers], sigma_deg: 5, correlation_s: 0.4, seed: 3, start_s: 0, end_s: 4, ramp_s: 0.3}
  rotate:
    - {axis: z, deg_per_s: 90, start_s: 3, end_s: 3.8, ramp_s: 0.1}
  leave_view:
    - {start_s: 2.5, duration_s: 1, transition_s: 0.3, direction: right, distance_mm: 400}

tracker:
  particles: 4
  fit_hand_scale: true

criteria:
  - {metric: tip_error_mm_mean, max: 25}
  - {metric: pct_frames_tip_error_below_mm.20, min: 60}
  - {metric: tracker_ms_p95, max: 30, optional: true}

expect: pass

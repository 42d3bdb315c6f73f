# Held-out set for the default forest's accuracy (ci/forest.sh --eval; tracker/FOREST.md):
# other seed and hand shapes than train.yaml (none of its four), the same views,
# distances, sensor and backgrounds.
seed: 90001
distance_mm: [150, 600]
egocentric_fraction: 0.4
palm_away_fraction: 0.25
shapes:
  - {length_mm: 172, palm_width_mm: 80, finger_thickness: 0.95}
  - {length_mm: 195, palm_width_mm: 90, finger_thickness: 1.05, ring_length_ratio: 1.04}
  - {length_mm: 168, palm_width_mm: 84, finger_thickness: 1.08, thumb_length_ratio: 0.93,
     index_length_ratio: 0.96}
sides: [right]
background: {wall_probability: 0.6, wall_gap_mm: [80, 400], sphere_probability: 0.3}

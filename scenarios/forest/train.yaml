# The default forest's training set (ci/forest.sh; tracker/FOREST.md): `handloop dataset`
# config (sim/DATASET.md). The dataset's defaults spelled out, so a change of default
# elsewhere does not change the default forest silently; the item count is in
# training.flags.
seed: 1
distance_mm: [150, 600]
egocentric_fraction: 0.4
palm_away_fraction: 0.25
shapes:
  - default
  - {length_mm: 160, palm_width_mm: 74, finger_thickness: 0.88}
  - {length_mm: 205, palm_width_mm: 96, finger_thickness: 1.12}
  - {length_mm: 180, palm_width_mm: 78, finger_thickness: 0.9, index_length_ratio: 1.05,
     pinky_length_ratio: 0.92}
sides: [right]
background: {wall_probability: 0.6, wall_gap_mm: [80, 400], sphere_probability: 0.3}

# Bin picking: eight Dolt T-parts dropped into a 300 x 200 x 150 mm bin (10 mm walls) on the
# floor; the pile settles in Bullet for each fill seed. The highest part whose centre is in
# the bin is the target, the other seven its movable neighbours, the walls and the floor
# fixed obstacles. The gripper comes in from above within 45 degrees.
name: bin_dolt
environment:
  planes: [{normal: [0, 0, 1], offset: 0}]
bin:
  inner_mm: [300, 200, 150]
  wall_mm: 10
  pose: {xyz_mm: [0, 0, 10]}
  fill: {object: ../objects/dolt_tthing.yaml, count: 8, drop_height_mm: 250}
  pick: top
approach: {direction: [0, 0, -1], cone_deg: 45}
thresholds: {w_min: 0.0, i_max: 0.1}
sampling: {n: 10000, count: targets, normal_tolerance_deg: 15, clearance_mm: 10}
filter: {distance_mm: 5, angle_deg: 15}            # the prefilter of the episodes
coverage_filter: {distance_mm: 10, angle_deg: 15}  # C's, as in the original
simulation: {rolling_friction_mm: 2}  # the parts roll, and rest, as plastic parts do
seed: 1

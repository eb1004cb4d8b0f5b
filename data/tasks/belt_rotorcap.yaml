# Belt picking (SPEC §4, scenes A/B): three rotor caps standing in a line on a flat belt,
# 75 mm apart along x; the middle one is the target. The gripper comes in from the belt's
# side (moving along +y) within 45 degrees.
name: belt_rotorcap
object: ../objects/rotorcap.yaml
object_pose: {xyz_mm: [0, 0, 0]}
environment:
  planes: [{normal: [0, 0, 1], offset: 0}]
neighbours:
  - {object: ../objects/rotorcap.yaml, pose: {xyz_mm: [-75, 0, 0]}}
  - {object: ../objects/rotorcap.yaml, pose: {xyz_mm: [75, 0, 0]}}
approach: {direction: [0, 1, 0], cone_deg: 45}
thresholds: {w_min: 0.0, i_max: 0.1}
sampling: {n: 10000, count: targets, normal_tolerance_deg: 15, clearance_mm: 10}
filter: {distance_mm: 5, angle_deg: 15}            # the prefilter of the episodes
coverage_filter: {distance_mm: 10, angle_deg: 15}  # C's, as in the original
seed: 1

# Belt picking with the Dolt T-part: three parts in a line 75 mm apart along x; the middle
# one is the target. Each lies on its flat +x face (the pose in which it rests: its centre
# of mass falls 12 mm inside that face's support, while upright it tips over), turned so
# that its 50 mm side lies along the line. Side approach (moving along +y) within 45 deg.
name: belt_dolt
object: ../objects/dolt_tthing.yaml
object_pose: {xyz_mm: [0, 0, 56.4], rpy_deg: [0, 90, 90]}
environment:
  planes: [{normal: [0, 0, 1], offset: 0}]
neighbours:
  - {object: ../objects/dolt_tthing.yaml, pose: {xyz_mm: [-75, 0, 56.4], rpy_deg: [0, 90, 90]}}
  - {object: ../objects/dolt_tthing.yaml, pose: {xyz_mm: [75, 0, 56.4], rpy_deg: [0, 90, 90]}}
approach: {direction: [0, 1, 0], cone_deg: 45}
thresholds: {w_min: 0.0, i_max: 0.1}
sampling: {n: 10000, normal_tolerance_deg: 15, clearance_mm: 10}
filter: {distance_mm: 5, angle_deg: 15}
seed: 1

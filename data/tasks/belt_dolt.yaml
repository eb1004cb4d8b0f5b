# Belt picking with the Dolt T-part in the method's authors' pose: three parts in a line
# 100 mm apart along x (the paper's 75 mm would make their 85 mm sides overlap); the middle
# one is the target. Each lies on its flat +x face (its centre of mass falls 11 mm inside
# that face's support; upright it tips over), turned so that its 50 mm side points along
# the approach and its 85 mm side along the line (mesh x -> world -z, y -> +y, z -> +x):
# grasps then close across its plates horizontally. The centre is 56.4 mm up, the mesh's
# reach below it, so that it rests on the belt (the authors' 60 mm drops it 3.6 mm).
# Side approach (moving along +y) within 45 deg.
name: belt_dolt
object: ../objects/dolt_tthing.yaml
object_pose: {xyz_mm: [0, 0, 56.396], rpy_deg: [0, 90, 0]}
environment:
  planes: [{normal: [0, 0, 1], offset: 0}]
neighbours:
  - {object: ../objects/dolt_tthing.yaml, pose: {xyz_mm: [-100, 0, 56.396], rpy_deg: [0, 90, 0]}}
  - {object: ../objects/dolt_tthing.yaml, pose: {xyz_mm: [100, 0, 56.396], rpy_deg: [0, 90, 0]}}
approach: {direction: [0, 1, 0], cone_deg: 45}
thresholds: {w_min: 0.0, i_max: 0.1}
sampling: {n: 10000, count: targets, normal_tolerance_deg: 15, clearance_mm: 10}
filter: {distance_mm: 5, angle_deg: 15}            # the prefilter of the episodes
coverage_filter: {distance_mm: 10, angle_deg: 15}  # C's, as in the original
seed: 1

# Table picking (SPEC §4, scene C): nine cylinders standing on a table on a 3 x 3 grid of
# 75 mm cells; the middle one is the target, approached from the top within 45 degrees.
# The same scene as `gripper-eval evaluate --example`.
name: table_cylinders
object: ../objects/cylinder.yaml
environment:
  planes: [{normal: [0, 0, 1], offset: 0}]
neighbours:
  - {object: ../objects/cylinder.yaml, pose: {xyz_mm: [-75, -75, 0]}}
  - {object: ../objects/cylinder.yaml, pose: {xyz_mm: [-75, 0, 0]}}
  - {object: ../objects/cylinder.yaml, pose: {xyz_mm: [-75, 75, 0]}}
  - {object: ../objects/cylinder.yaml, pose: {xyz_mm: [0, -75, 0]}}
  - {object: ../objects/cylinder.yaml, pose: {xyz_mm: [0, 75, 0]}}
  - {object: ../objects/cylinder.yaml, pose: {xyz_mm: [75, -75, 0]}}
  - {object: ../objects/cylinder.yaml, pose: {xyz_mm: [75, 0, 0]}}
  - {object: ../objects/cylinder.yaml, pose: {xyz_mm: [75, 75, 0]}}
approach: {direction: [0, 0, -1], cone_deg: 45}
sampling: {n: 500}
seed: 1

# The table scene under a low shelf (issue "approach planning"): the nine cylinders of
# table_cylinders, and a shelf board 250 mm above the table that reaches 30 mm past the
# target's axis from the -x side. A straight top approach from 300 mm back crosses the
# board for most grasps; bent paths inside the 45-degree cone come in from +x.
name: table_shelf
object: ../objects/cylinder.yaml
environment:
  planes: [{normal: [0, 0, 1], offset: 0}]
  boxes: [{size_mm: [400, 500, 20], pose: {xyz_mm: [-170, 0, 260]}}]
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

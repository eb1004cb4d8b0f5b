# A recorded cell: three real Kinect frames of a cardboard box beside an open laptop on a
# carpet floor (../shared/data/recorded/kinect_box_laptop). The box is found in each frame
# (a box fitted to the points above the levelled floor); the laptop stays in the map as a
# scanned obstacle. The jaws come from the top within 45°.
name: recorded_box
# The box's shape is the fitted one; its mass and friction are these.
object: {name: carton, shape: {type: box, size_mm: [200, 120, 100]}, mass: 0.3, friction: 0.5}
locate:
  fit: box
  # Of the clusters above the floor, the one whose box (long, short, height) lies in this
  # range: the laptop's is longer and taller.
  size: {min_mm: [100, 60, 50], max_mm: [300, 200, 200]}
  cluster_tolerance_mm: 10
environment:
  planes: [{normal: [0, 0, 1], offset: 0}]
  capture:
    depth: ../../../shared/data/recorded/kinect_box_laptop/frame_*_depth.tiff
    intrinsics: ../../../shared/data/recorded/kinect_box_laptop/intrinsics.yaml
    # Camera frame (z forward, y down): the floor within 1.6 m; the wall and cupboards
    # behind are cut.
    crop: {min: [-1, -1, 0.3], max: [1, 1, 1.6]}
    voxel_mm: 5
    resolution_mm: 5
approach: {direction: [0, 0, -1], cone_deg: 45}
sampling: {n: 1000}
seed: 1

# A scanned cell: PCL's stereo scan of a table top with a mug (../shared/data/clouds), turned
# into a 5 mm OctoMap on the fly (and cached). A rotor cap stands on the table 13 cm from the
# mug's axis, on the side away from its handle; the gripper comes from the top within 45°.
name: scan_table_rotorcap
object: ../objects/rotorcap.yaml
object_pose: {xyz_mm: [-140, -110, 0]}
environment:
  # The levelled table top (z = 0) carries the part: the scan's points under it and within
  # remove_tolerance of it are removed, so the plane, not the scan, supports it.
  planes: [{normal: [0, 0, 1], offset: 0}]
  capture:
    cloud: ../../../shared/data/clouds/pcl_table_scene_mug_stereo_textured.pcd
    # Scan frame (the camera looks along -z): keep depths up to 1.5 m, the table and the mug;
    # uncropped, the dominant plane is the room's floor 1.9 m away.
    crop: {min: [-3, -3, -1.5], max: [3, 3, 0]}
    voxel_mm: 5
    resolution_mm: 5
approach: {direction: [0, 0, -1], cone_deg: 45}
sampling: {n: 10000}
seed: 1

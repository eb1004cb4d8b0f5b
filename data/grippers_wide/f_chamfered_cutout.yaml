# The reference jaw f_chamfered_cutout on a wide-stroke gripper: 250 mm opening and 100 N instead of
# 100 mm and 50 N, for parts wider than the reference gripper opens (the recorded box).
# Reference jaw f: chamfered (25 mm x 45 deg) with the 10 mm x 120 deg cutout at the TCP.
name: f_chamfered_cutout_250
jaw:
  length_mm: 100
  width_mm: 20
  depth_mm: 25
  chamfer: {depth_mm: 25, angle_deg: 45}
  cutout: {type: prismatic, depth_mm: 10, angle_deg: 120, position_mm: 20}
tcp_offset_mm: 20
max_opening_mm: 250
max_force: 100
max_speed: 0.1
friction: 0.4

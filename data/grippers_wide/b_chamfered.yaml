# The reference jaw b_chamfered on a wide-stroke gripper: 250 mm opening and 100 N instead of
# 100 mm and 50 N, for parts wider than the reference gripper opens (the recorded box).
# Reference jaw b: standard with a 25 mm x 45 deg chamfer at the tip's outer edge.
name: b_chamfered_250
jaw:
  length_mm: 100
  width_mm: 20
  depth_mm: 25
  chamfer: {depth_mm: 25, angle_deg: 45}
tcp_offset_mm: 20
max_opening_mm: 250
max_force: 100
max_speed: 0.1
friction: 0.4

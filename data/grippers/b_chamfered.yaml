# Reference jaw b: standard with a 25 mm x 45 deg chamfer at the tip's outer edge.
name: b_chamfered
jaw:
  length_mm: 100
  width_mm: 20
  depth_mm: 25
  chamfer: {depth_mm: 25, angle_deg: 45}
tcp_offset_mm: 20
max_opening_mm: 100
max_force: 50
max_speed: 0.1
friction: 0.4

# The reference jaw c_flat on a wide-stroke gripper: 250 mm opening and 100 N instead of
# 100 mm and 50 N, for parts wider than the reference gripper opens (the recorded box).
# Reference jaw c: flat 100 x 25 x 5 mm.
name: c_flat_250
jaw: {length_mm: 100, width_mm: 25, depth_mm: 5}
tcp_offset_mm: 20
max_opening_mm: 250
max_force: 100
max_speed: 0.1
friction: 0.4

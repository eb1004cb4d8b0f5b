# The reference jaw d_square on a wide-stroke gripper: 250 mm opening and 100 N instead of
# 100 mm and 50 N, for parts wider than the reference gripper opens (the recorded box).
# Reference jaw d: square 100 x 10 x 10 mm.
name: d_square_250
jaw: {length_mm: 100, width_mm: 10, depth_mm: 10}
tcp_offset_mm: 20
max_opening_mm: 250
max_force: 100
max_speed: 0.1
friction: 0.4

# The reference jaw a_standard on a wide-stroke gripper: 250 mm opening and 100 N instead of
# 100 mm and 50 N, for parts wider than the reference gripper opens (the recorded box).
# Reference jaw a (SPEC §4): standard 100 x 20 x 25 mm, 50 N, opening 100 mm, plastic.
name: a_standard_250
jaw: {length_mm: 100, width_mm: 20, depth_mm: 25}
tcp_offset_mm: 20
max_opening_mm: 250
max_force: 100
max_speed: 0.1
friction: 0.4

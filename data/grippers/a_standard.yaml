# Reference jaw a (SPEC §4): standard 100 x 20 x 25 mm, 50 N, opening 100 mm, plastic.
name: a_standard
jaw: {length_mm: 100, width_mm: 20, depth_mm: 25}
tcp_offset_mm: 20
max_opening_mm: 100
max_force: 50
max_speed: 0.1
friction: 0.4

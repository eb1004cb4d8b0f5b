# Reference jaw c: flat 100 x 25 x 5 mm.
name: c_flat
jaw: {length_mm: 100, width_mm: 25, depth_mm: 5}
tcp_offset_mm: 20
max_opening_mm: 100
max_force: 50
max_speed: 0.1
friction: 0.4

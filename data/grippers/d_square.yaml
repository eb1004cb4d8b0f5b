# Reference jaw d: square 100 x 10 x 10 mm.
name: d_square
jaw: {length_mm: 100, width_mm: 10, depth_mm: 10}
tcp_offset_mm: 20
max_opening_mm: 100
max_force: 50
max_speed: 0.1
friction: 0.4

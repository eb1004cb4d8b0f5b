# Reference jaw g: clumsy 100 x 20 x 50 mm.
name: g_clumsy
jaw: {length_mm: 100, width_mm: 20, depth_mm: 50}
tcp_offset_mm: 20
max_opening_mm: 100
max_force: 50
max_speed: 0.1
friction: 0.4

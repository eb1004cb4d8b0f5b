# The table scene's cylinder (SPEC §4, scene C): r 20 mm, h 100 mm, 1 kg, standing on z = 0.
name: cylinder
shape: {type: cylinder, radius_mm: 20, height_mm: 100, segments: 32}
mass: 1.0
friction: 0.4

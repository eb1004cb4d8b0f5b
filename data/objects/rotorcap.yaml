# The rotor cap, an industrial part (45 x 45 x 115 mm), from the shared test data.
name: rotorcap
mesh: ../../../shared/data/meshes/rotorcap.stl
mesh_units: m
mass: 1.0
friction: 0.4

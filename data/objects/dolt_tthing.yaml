# The "Dolt" T-shaped part with side cuts (113 x 50 x 85 mm). Its mesh has a slit along its
# mid-plane (414 open edges in two loops): `holes: cap` zips each loop shut along its
# shortest chords.
name: dolt_tthing
mesh: ../../../shared/data/meshes/dolt_tthing.stl
mesh_units: m
holes: cap
mass: 1.0
friction: 0.4

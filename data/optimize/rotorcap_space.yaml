# The standard jaw (grippers/a_standard.yaml: 100 x 20 x 25 mm) on the rotor-cap belt
# (tasks/belt_rotorcap.yaml: 45 x 45 x 115 mm caps, 75 mm apart). The bounds hold the
# reference jaws' values and keep the parts of a jaw apart: a chamfer no deeper than the
# thinnest jaw, a cutout shallower than it and clear of the tip, a TCP short of the shortest
# jaw. Of uniform draws, all are valid designs from a_standard and 99.8% from e_cutout or
# f_chamfered_cutout (the rest put a deep V too near the tip). The cutout bounds act only on
# a jaw that has a cutout (e, f); a_standard has none, so from it they change nothing.
parameters:
  jaw.length: {min_mm: 60, max_mm: 140}
  jaw.depth: {min_mm: 15, max_mm: 40}
  jaw.chamfer.depth: {min_mm: 0, max_mm: 15}
  jaw.chamfer.angle: {min_deg: 20, max_deg: 70}
  jaw.cutout.depth: {min_mm: 2, max_mm: 12}
  jaw.cutout.position: {min_mm: 20, max_mm: 45}
  tcp_offset: {min_mm: 5, max_mm: 40}
constraints: {stress: 0.5}  # a design whose jaw takes more than half its stress limit is refused
samples: 300
seeds: 3
budget: 40

# The standard jaw (grippers/a_standard.yaml: 100 x 20 x 25 mm, TCP 20 mm behind the tip)
# on the rotor-cap belt (tasks/belt_rotorcap.yaml: 45 x 45 x 115 mm caps, 75 mm apart).
# The bounds hold the reference jaws' values and keep the parts of a jaw apart: a chamfer no
# deeper than the thinnest jaw, a TCP short of the shortest one. Jaw a has no cutout, so a
# cutout's depth or position would change nothing from it and is left out.
parameters:
  jaw.length: {min_mm: 60, max_mm: 140}
  jaw.width: {min_mm: 10, max_mm: 30}
  jaw.depth: {min_mm: 15, max_mm: 40}
  jaw.chamfer.depth: {min_mm: 0, max_mm: 15}
  jaw.chamfer.angle: {min_deg: 20, max_deg: 70}
  tcp_offset: {min_mm: 5, max_mm: 40}
constraints: {stress: 0.5}  # a jaw that takes more than half its stress limit is refused
# Q's spread between seeds for jaw a is 0.009 at N = 300 and 0.012 at N = 1000 (10 seeds
# each): the 50 perturbed copies behind the robustness index set it, not N. Three seeds put
# the mean's spread near 0.005.
samples: 300
seeds: 3
budget: 60
compare: [../grippers/*.yaml]  # the seven reference jaws, on the same seeds, after the search

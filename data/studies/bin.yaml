# Bin picking: the seven reference jaws on a bin of twelve rotor caps and a bin of eight
# Dolt parts, each filled ten times (seeds 1..10 are fills); the top part of each fill is
# the target.
#   gripper-eval study data/studies/bin.yaml --out out/bin
name: bin
grippers: [../grippers/*.yaml]
tasks: [../tasks/bin_rotorcap.yaml, ../tasks/bin_dolt.yaml]
seeds: 10
overrides: {samples: 2000}

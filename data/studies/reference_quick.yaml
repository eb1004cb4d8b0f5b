# The reference study (reference.yaml) with N = 200 targets per evaluation: the same
# 7 grippers x 3 scenes x 10 seeds, for a quick look.
#   gripper-eval study data/studies/reference_quick.yaml --out out/reference_quick
name: reference_quick
grippers: [../grippers/*.yaml]
tasks: [../tasks/belt_rotorcap.yaml, ../tasks/belt_dolt.yaml, ../tasks/table_cylinders.yaml]
seeds: 10
overrides: {samples: 200}

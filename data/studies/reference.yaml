# The reference study of SPEC §4: the seven reference jaws on the three scenes, ten
# repetitions of N = 10 000 targets each (the paper's N; each task's sampling.count).
#   gripper-eval study data/studies/reference.yaml --out out/reference
name: reference
grippers: [../grippers/*.yaml]
tasks: [../tasks/belt_rotorcap.yaml, ../tasks/belt_dolt.yaml, ../tasks/table_cylinders.yaml]
seeds: 10
overrides: {samples: 10000}

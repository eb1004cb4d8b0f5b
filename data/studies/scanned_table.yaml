# The seven reference grippers on the scanned table (a rotor cap beside a real, scanned
# mug), N = 10 000, one seed: about 2 minutes on 2 cores.
#   gripper-eval study data/studies/scanned_table.yaml --out out/scanned_table
name: scanned_table
grippers: [../grippers/*.yaml]
tasks: [../tasks/scan_table_rotorcap.yaml]
seeds: [1]

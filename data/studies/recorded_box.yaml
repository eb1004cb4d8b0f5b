# The seven reference jaws, on a wide-stroke gripper (250 mm, 100 N), picking the recorded
# box from the top in each of the three real Kinect frames; the laptop beside it is a
# scanned obstacle. metrics.csv gives each frame's row and, under the task's own name, the
# mean and sd over the frames.
#   gripper-eval study data/studies/recorded_box.yaml --out out/recorded_box
name: recorded_box
grippers: [../grippers_wide/*.yaml]
tasks: [../tasks/recorded_box.yaml]
seeds: [1]

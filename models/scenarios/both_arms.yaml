# The whole table with both arms: the default station (default.yaml) with the left arm working too, the
# right arm's mirror image (equal joint angles, its own sponge), the head turned to see the table that
# both arms clean, and one bin under the whole front edge. Keys left out are default.yaml's.
# Angles in degrees, lengths in metres, root frame: x backward, y to the robot's right, z up.
name: both_arms
arms: [right, left]

# The gaze that shows the rectangle x in [-0.29, -0.15], y in [-0.27, 0.27] (both arms' flat-sponge reach
# and a margin) at least 8 px inside the right eye's image, as large as it fits with the table's front
# edge low in the image and no part of the robot in view (experiments/whole_table/gaze.py). The right eye
# sits 3.4 cm right of the middle, so it turns a little to the left (neck yaw +8°, eyes' version +5°).
fixed_joints_deg:
  torso_pitch: 0.0
  torso_roll: 0.0
  torso_yaw: 0.0
  neck_pitch: -32.5
  neck_roll: 0.0
  neck_yaw: 8.0

camera:
  eyes_tilt_deg: -27.5
  eyes_version_deg: 5.0

# The left arm: the right arm's gains and home, which at equal angles raise it to the left side, out of
# the eye's view.
left_arm:
  kp: [240.0, 240.0, 180.0, 180.0, 36.0, 36.0, 36.0]
  kd: [4.95, 4.95, 3.68, 3.68, 1.23, 1.23, 1.23]
  joint_damping: [1.0, 1.0, 1.0, 1.0, 0.3, 0.3, 0.3]
  home_deg: [-95.0, 110.0, 0.0, 20.0, 0.0, 0.0, 0.0]
  gravity_compensation: true

# 82 cm long, centred: its inside runs 15 cm past either arm's reach along the front edge.
bin:
  model: models/urdf/bin_wide.urdf
  xyz: [-0.12, 0.0, -0.04]

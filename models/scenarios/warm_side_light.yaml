# The whole table with both arms (both_arms.yaml, every key but the name and the appearance) on a checked
# tablecloth under a warm light from the robot's right, low as a lamp or an evening window: a room's light
# far from the default headlight along the eye's axis, kept to rerun where the network read compact lentil
# clusters as ink. E.g. icub-drake simulate --scenario warm_side_light --task sweep --dirt
# tests/data/layouts/tight_cluster.json. Keys left out are default.yaml's.
# Angles in degrees, lengths in metres, root frame: x backward, y to the robot's right, z up.
name: warm_side_light
arms: [right, left]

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

left_arm:
  kp: [240.0, 240.0, 180.0, 180.0, 36.0, 36.0, 36.0]
  kd: [4.95, 4.95, 3.68, 3.68, 1.23, 1.23, 1.23]
  joint_damping: [1.0, 1.0, 1.0, 1.0, 0.3, 0.3, 0.3]
  home_deg: [-95.0, 110.0, 0.0, 20.0, 0.0, 0.0, 0.0]
  gravity_compensation: true

bin:
  model: models/urdf/bin_wide.urdf
  xyz: [-0.12, 0.0, -0.04]

# The built-in blue gingham (2.5 cm checks) and one directional light in the room: from the robot's right,
# 30° above the table, at 3000 K (appearance.kelvin_rgb(3000), a warm-white bulb). 1.8 × sin 30° puts
# the table's red channel at 0.9 of white, as the drawn lights' exposure does (appearance.RANDOM_RANGES).
appearance:
  table_texture: cloth
  texture_size_m: 0.2
  lights:
    - type: directional
      frame: world
      direction: [0.0, -0.866, -0.5]
      intensity: 1.8
      color: [1.0, 0.695, 0.431]

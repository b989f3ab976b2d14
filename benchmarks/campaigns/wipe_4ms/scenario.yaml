name: default_4ms
robot: iCubLisboa01
arms:
- right
fixed_joints_deg:
  torso_pitch: 0.0
  torso_roll: 0.0
  torso_yaw: 0.0
  neck_pitch: -35.0
  neck_roll: 0.0
  neck_yaw: -10.0
arm:
  kp:
  - 240.0
  - 240.0
  - 180.0
  - 180.0
  - 36.0
  - 36.0
  - 36.0
  kd:
  - 4.95
  - 4.95
  - 3.68
  - 3.68
  - 1.23
  - 1.23
  - 1.23
  home_deg:
  - -95.0
  - 110.0
  - 0.0
  - 20.0
  - 0.0
  - 0.0
  - 0.0
  gravity_compensation: true
  joint_damping:
  - 1.0
  - 1.0
  - 1.0
  - 1.0
  - 0.3
  - 0.3
  - 0.3
left_arm:
  kp:
  - 240.0
  - 240.0
  - 180.0
  - 180.0
  - 36.0
  - 36.0
  - 36.0
  kd:
  - 4.95
  - 4.95
  - 3.68
  - 3.68
  - 1.23
  - 1.23
  - 1.23
  home_deg:
  - -95.0
  - 110.0
  - 0.0
  - 20.0
  - 0.0
  - 0.0
  - 0.0
  gravity_compensation: true
  joint_damping:
  - 1.0
  - 1.0
  - 1.0
  - 1.0
  - 0.3
  - 0.3
  - 0.3
camera:
  width: 320
  height: 240
  fx: 219.88
  fy: 220.363
  cx: 167.297
  cy: 125.909
  k1: -0.387
  k2: 0.116
  distortion: true
  eyes_tilt_deg: -28.0
  eyes_version_deg: 0.0
  eyes_vergence_deg: 0.0
  forward_offset: 0.035
  near: 0.02
  far: 3.0
contact:
  time_step: 0.004
  discrete_contact_approximation: lagged
  sponge_hydroelastic_modulus: 10000.0
  sponge_hunt_crossley_dissipation: 5.0
  sponge_friction: 1.0
  table_friction: 0.3
table:
  model: models/urdf/table.urdf
  xyz:
  - -0.15
  - 0.0
  - -0.03
bin:
  model: models/urdf/bin.urdf
  xyz:
  - -0.12
  - 0.18
  - -0.04
tool_model: models/urdf/sponge_tool.urdf
lentil_model: models/urdf/lentil.urdf
appearance:
  table_texture: ''
  texture_size_m: 0.2
  table_color: []
  lights: []
  distractors: []

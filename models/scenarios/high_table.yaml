# The default station at a table 3 cm higher, the bin with it, and the torso leaned back 7.5° (2.5° per
# centimetre, `config.torso_pitch_for_table`) so that the arm reaches the table's front edge flat, where
# sweeps end (experiments/reach/higher_tables.py). Keys left out are default.yaml's.
name: high_table

fixed_joints_deg:
  torso_pitch: -7.5
  torso_roll: 0.0
  torso_yaw: 0.0
  neck_pitch: -35.0
  neck_roll: 0.0
  neck_yaw: -10.0

table:
  model: models/urdf/table.urdf
  xyz: [-0.15, 0.0, 0.0]
bin:
  model: models/urdf/bin.urdf
  xyz: [-0.12, 0.18, -0.01]

# The cleaning station of "iCub, clean the table!" (Section III-B): the Lisbon iCub, torso at zero,
# head gazing at the table, right arm raised out of the right eye's view, a table 15 cm in front of
# the robot and 3 cm below its root frame, a bin in the gap, a sponge on the right palm.
# Angles in degrees, lengths in metres, root frame: x backward, y to the robot's right, z up.
#
# The default station with the first default's softer arm (the default until 2026-12-15): half the PD gains, the
# wrist's damping in the joint. The campaigns made before the default's arm changed (sweep_v5,
# wipe_cnn_v5, wipe, ... in benchmarks/campaigns/) ran on this arm; kept to reproduce and compare them.
name: soft_arm
robot: iCubLisboa01

# Everything but the right arm is welded here. The paper keeps torso and head fixed; this gaze puts the
# whole reachable band x in [-0.28, -0.16], y in [-0.02, 0.28] in the lower middle of the right image.
fixed_joints_deg:
  torso_pitch: 0.0
  torso_roll: 0.0
  torso_yaw: 0.0
  neck_pitch: -35.0
  neck_roll: 0.0
  neck_yaw: -10.0

arm:
  # PD set-point gains of the 7 right-arm actuators (N·m/rad, N·m·s/rad): shoulder pitch, roll, yaw,
  # elbow, wrist prosup, pitch, yaw. Gravity is compensated (as the iCub's controllers do), so the PD
  # only resists the press, friction and tracking errors. Measured on a wipe episode (seed 5): a third
  # of these gains tracked the path with 7.4 mm RMS error in contact, these with 3.4 mm (target 5 mm).
  kp: [120.0, 120.0, 90.0, 90.0, 18.0, 18.0, 18.0]
  kd: [3.5, 3.5, 2.6, 2.6, 0.17, 0.17, 0.17]
  # Every joint keeps icub-models' damping of 1 N·m·s/rad (an empty list: the URDF's).
  joint_damping: []
  # Raised to the side, out of the camera's view (shoulder roll near 30° would hang in front of the eye).
  home_deg: [-95.0, 110.0, 0.0, 20.0, 0.0, 0.0, 0.0]
  gravity_compensation: true

camera:
  # Lisbon right eye at 320x240, calibration in force 2014-2022, radial distortion applied with OpenCV.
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
  # The eye origin lies inside the head's visual mesh: render from 3.5 cm ahead along the optical axis.
  forward_offset: 0.035
  near: 0.02
  far: 3.0

contact:
  # Chosen by benchmarks/bench_contact_solver.py (numbers in BENCHMARKS.md).
  time_step: 0.002
  discrete_contact_approximation: lagged
  # The sponge is a compliant-hydroelastic box 13 x 5 cm face, 6 cm tall. Drake's box pressure field
  # rises linearly from the surface to E at the medial axis, 2.5 cm in, so a flat press of depth d
  # gives F = E * A * d / 0.025 with A = 65 cm^2: E = 10 kPa (a soft foam; eraser foams are 10-100 kPa)
  # makes 2 N a 0.8 mm and 10 N a 3.8 mm compression. Then a palm tilt of up to ~0.3° (0.7 mm across
  # the 13 cm width) still leaves the whole face in contact at 2 N, while at 10 N the foam is far from
  # bottoming out. A stiffer foam would lift one edge off at the tilts differential IK leaves.
  sponge_hydroelastic_modulus: 10000.0
  # Hunt-Crossley dissipation (s/m): foam is lossy; 5 s/m damps the press in a few tens of ms without
  # making the contact sticky (dissipation force = 5 s/m * v * F, negligible at wiping speeds).
  sponge_hunt_crossley_dissipation: 5.0
  # Friction per surface; Drake combines a pair's as 2 m1 m2 / (m1 + m2). The sponge's face grips
  # (foam, 1.0) and the laminate top is slippery (0.3): sponge on table 0.46, lentil (0.4) on sponge 0.57
  # and on table 0.34. A lentil the pressed sponge lands on is then carried with it, as on a real table;
  # with 0.5 for both it was held back by the table and left behind at half the sponge's speed
  # (tests/test_models.py).
  sponge_friction: 1.0
  table_friction: 0.3

table:
  model: models/urdf/table.urdf
  xyz: [-0.15, 0.0, -0.03]
bin:
  model: models/urdf/bin.urdf
  xyz: [-0.12, 0.18, -0.04]
tool_model: models/urdf/sponge_tool.urdf
lentil_model: models/urdf/lentil.urdf

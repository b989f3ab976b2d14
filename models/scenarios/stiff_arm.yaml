# The default station with a stiffer right arm (see arm:). Everything else is models/scenarios/default.yaml's.
name: stiff_arm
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
  # The default scenario's arm made stiffer (session 6; benchmarks/sweep_tracking.md, BENCHMARKS.md
  # "stiff_arm"): the shoulder and elbow gains doubled (kd x 1.41, the same damping ratio), and at the
  # wrist the viscous damping moved from the joint into the PD. icub-models gives every joint a damping of
  # 1 N·m·s/rad (with a 100 rad/s velocity limit: placeholders); a joint's damping brakes any motion, so
  # the wrist motors (0.45-0.65 N·m) cannot turn it faster than ~0.5 rad/s and sat at their effort limit
  # through most of a sweep's slide along the table's edge. The PD's damping acts on the error to the
  # set-point's velocity instead, so following a moving set-point costs it nothing. 0.3 is kept at the
  # joint: with 0.05 (kd 1.0) the first sweep pass of seed 0 diverged.
  kp: [240.0, 240.0, 180.0, 180.0, 36.0, 36.0, 36.0]
  kd: [4.95, 4.95, 3.68, 3.68, 1.23, 1.23, 1.23]
  joint_damping: [1.0, 1.0, 1.0, 1.0, 0.3, 0.3, 0.3]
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
  # Felt on laminate: a kinetic friction coefficient of about 0.5.
  sponge_friction: 0.5
  table_friction: 0.5

table:
  model: models/urdf/table.urdf
  xyz: [-0.15, 0.0, -0.03]
bin:
  model: models/urdf/bin.urdf
  xyz: [-0.12, 0.13, -0.04]
tool_model: models/urdf/sponge_tool.urdf
lentil_model: models/urdf/lentil.urdf

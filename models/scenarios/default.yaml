# The cleaning station of "iCub, clean the table!" (Section III-B): the Lisbon iCub, torso at zero,
# head gazing at the table, right arm raised out of the right eye's view, a table 15 cm in front of
# the robot and 3 cm below its root frame, a bin in the gap, a sponge on the right palm.
# Angles in degrees, lengths in metres, root frame: x backward, y to the robot's right, z up.
name: default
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
  # only resists the press, friction and tracking errors. These are twice the gains of the first
  # default (models/scenarios/soft_arm.yaml; kd x 1.41, the same damping ratio), which tracked within
  # 5 mm in wiping but not in sweeping (worst 9.3 mm): with these, 50 episodes per task and condition
  # stayed within 4.8 mm (README, "Closed loop"; experiments/sweeping/sweep_tracking.md).
  kp: [240.0, 240.0, 180.0, 180.0, 36.0, 36.0, 36.0]
  kd: [4.95, 4.95, 3.68, 3.68, 1.23, 1.23, 1.23]
  # Viscous damping in the joints themselves (N·m·s/rad). icub-models gives every joint 1 (with a
  # 100 rad/s velocity limit: placeholders); a joint's damping brakes any motion, so the wrist motors
  # (0.45-0.65 N·m) could not turn it faster than ~0.5 rad/s and sat at their effort limit through most
  # of a sweep's slide along the table's edge. At the wrist most of it moved into the PD's kd, which acts
  # on the error to the set-point's velocity, so following a moving set-point costs nothing. 0.3 is kept
  # at the joint: with 0.05 (kd 1.0) the first sweep pass of seed 0 diverged.
  joint_damping: [1.0, 1.0, 1.0, 1.0, 0.3, 0.3, 0.3]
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
  # Against a lentil (a point-contact body) the same foam is a spring of E * 5 mm, so the face closes
  # over the lentils it lands on and stays on the table (icub_drake.station.foam_point_stiffness).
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

# How the scene looks to the cameras (icub_drake.appearance); everything below is the paper's plain table.
# table_texture: "" (the model's white), wood, cloth, perlin, or the path of an RGB image (from the working
# directory), tiled in squares of texture_size_m; table_color: (r, g, b) in [0, 1] multiplying the top;
# lights: the renderer's lights (none: its headlight), e.g. {type: directional, frame: camera,
# direction: [0.3, 0, 1], intensity: 1.2, color: [1, 0.9, 0.8]}; distractors: objects on the table where
# the arm never goes, e.g. {kind: cup, xy: [-0.32, -0.08], yaw_deg: 0}. `--appearance random` draws them.
appearance:
  table_texture: ""
  texture_size_m: 0.2
  table_color: []
  lights: []
  distractors: []

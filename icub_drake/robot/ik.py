"""Inverse kinematics of the sponge: arm angles that put the sponge face flat on a table point.

Used to place the arm (tests, the teacher's approach pose, the press benchmark). Rotation about the
vertical is left free within a bound because the iCub's wrist limits it tightly (docs/design.md).
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.solvers import Solve

from icub_drake.config import check_arm

# A posture with the palm down over the middle of the reachable band: a good IK seed and a
# posture to stay near (shoulder pitch, roll, yaw, elbow, wrist prosup, pitch, yaw; degrees).
TABLE_POSTURE_DEG = np.array([-45.0, 30.0, 30.0, 70.0, 0.0, -20.0, 0.0])
EXTRA_SEEDS_DEG = ([-20.0, 55.0, 50.0, 90.0, 30.0, -10.0, 0.0], [-10.0, 90.0, 80.0, 85.0, -18.0, -50.0, 5.0],
                   [-40.0, 30.0, 80.0, 98.0, 45.0, 0.0, -11.0], [-60.0, 20.0, 40.0, 100.0, 0.0, -30.0, 0.0])
PALM_DOWN = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]])
YAW_WEIGHT = 10.0
# The sponge's preferred rotation about the vertical, from palm-down-fingers-forward, towards the robot's
# left: the iCub's palm-down hand points inwards. At 0° the wrist yaw sits at its 25° limit and
# differential IK stalls on some 20 cm wipes; at 30° the wrist is centred and every test line tracks.
NATURAL_YAW_DEG = 30.0


def sponge_ik(plant, plant_context, sponge_face, arm_joints, p_W: np.ndarray, *,
              tilt_tol_deg: float = 0.2, position_tol: float = 1e-4, q_seed: np.ndarray | None = None,
              yaw_weight: float = YAW_WEIGHT, yaw_deg: float = None, side: str = "right") -> np.ndarray:
    """Arm angles (7,) that put the sponge face centre at `p_W` (3,) with the face horizontal.

    `sponge_face` and `arm_joints` are arm `side`'s. The face normal (+z of the sponge face frame) points
    down within `tilt_tol_deg`. Rotation about the vertical is not constrained but costs
    `yaw_weight`·(1 − cos Δψ) away from `yaw_deg` (default `NATURAL_YAW_DEG` for the right arm, its mirror
    −`NATURAL_YAW_DEG` for the left) past palm-down-fingers-forward (`PALM_DOWN`): without it the posture
    cost alone turns the sponge by up to 60°. The seeds and the posture to stay near serve both arms, whose
    equal angles are mirror images. Raises ValueError naming the point when no in-limit solution is found.
    """
    check_arm(side)
    p_W = np.asarray(p_W, dtype=float)
    if p_W.shape != (3,) or not np.all(np.isfinite(p_W)):
        raise ValueError(f"p_W = {p_W!r}; expected 3 finite coordinates in metres")
    ik = InverseKinematics(plant, plant_context)
    world = plant.world_frame()
    tol = np.full(3, position_tol)
    ik.AddPositionConstraint(sponge_face, np.zeros(3), world, p_W - tol, p_W + tol)
    ik.AddAngleBetweenVectorsConstraint(world, [0.0, 0.0, -1.0], sponge_face, [0.0, 0.0, 1.0], 0.0, np.deg2rad(tilt_tol_deg))
    if yaw_weight > 0:
        natural = NATURAL_YAW_DEG if side == "right" else -NATURAL_YAW_DEG
        yaw = np.deg2rad(natural if yaw_deg is None else yaw_deg)
        R_W_preferred = RotationMatrix.MakeZRotation(yaw) @ RotationMatrix(PALM_DOWN)
        ik.AddOrientationCost(world, R_W_preferred, sponge_face, RotationMatrix(), yaw_weight)
    q = ik.q()
    q_nominal = np.deg2rad(TABLE_POSTURE_DEG)
    indices = [j.position_start() for j in arm_joints]
    ik.prog().AddQuadraticErrorCost(np.eye(len(indices)), q_nominal, q[indices])
    # The solver is local: when the given seed fails, the table posture and a few others are tried.
    seeds = ([] if q_seed is None else [np.asarray(q_seed, float)]) + [q_nominal] + [np.deg2rad(s) for s in EXTRA_SEEDS_DEG]
    start = plant.GetPositions(plant_context).copy()
    for seed in seeds:
        start[indices] = seed
        result = Solve(ik.prog(), start)
        if result.is_success():
            break
    else:
        raise ValueError(f"no in-limit arm configuration puts the sponge face flat at {p_W.round(4).tolist()} m")
    return result.GetSolution(q)[indices]


def sponge_fk(plant, sponge_face, arm_joints):
    """Forward kinematics of the sponge: a function arm angles (7,) → the sponge face centre (3,) in the
    world, the rest of the robot at its default posture (its own context: it leaves no other one changed)."""
    context = plant.CreateDefaultContext()

    def fk(q: np.ndarray) -> np.ndarray:
        for joint, angle in zip(arm_joints, q):
            joint.set_angle(context, float(angle))
        return sponge_face.CalcPoseInWorld(context).translation()

    return fk


def palm_down_pose(p_W: np.ndarray) -> RigidTransform:
    """X_WE with the palm down and the fingers forward (−x of the root), at `p_W` (3,)."""
    return RigidTransform(RotationMatrix(PALM_DOWN), np.asarray(p_W, dtype=float))

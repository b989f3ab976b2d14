"""Differential IK of the sponge: Drake's ``DoDifferentialInverseKinematics`` set up for the iCub's right arm.

The iCub's Cartesian controller in the paper "favours position over orientation". Drake's formulation
tracks every selected component of the end-effector twist exactly in direction (J·v = α·V, 0 ≤ α ≤ 1),
so "weighting" a component means keeping it or leaving it out: position (3) and the face's tilt
(rotation about the two horizontal axes: 2) are tracked, rotation about the face normal — the vertical
when the sponge is flat — is left free. With that rotation free (docs/design.md), a 25 cm wipe was tracked
to 1.6 mm with 0.24° of palm tilt; the wrist allows so little of it that tracking it costs position.
What the free rotation does is decided by the null-space term, which pulls the arm gently towards a
nominal posture (the posture at the start of the contact, typically).

Only the 7 right-arm joints move; the plant may hold other degrees of freedom (e.g. lentil bodies), whose
Jacobian columns are dropped. `SpongeDiffIk.step` is the kinematic stepper used to record
demonstrations; a later DiffIkController LeafSystem calls `SpongeDiffIk.velocities` from its update.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import (
    DifferentialInverseKinematicsParameters,
    DifferentialInverseKinematicsStatus,
    DoDifferentialInverseKinematics,
)
from pydrake.multibody.tree import JacobianWrtVariable

# Joint speed limit, rad/s, on every arm joint. The URDF's 100 rad/s is a placeholder. A human wiping at
# 25 cm/s with the hand ~0.3 m from the shoulder needs well under 1 rad/s at any joint; 1.2 rad/s
# (≈ 70°/s) leaves room for the wrist to correct tilt while keeping motions at speeds the iCub's
# position interface is normally run at (tens of degrees per second), far from its motors' maxima.
ARM_VELOCITY_LIMIT = 1.2
# Joint acceleration limit, rad/s², off by default: with it, a joint arriving fast at its position limit
# cannot stop within the step and Drake's QP becomes infeasible (kNoSolutionFound) instead of slowing;
# smoothness comes from the minimum-jerk plans instead.
ARM_ACCELERATION_LIMIT = None
# Null-space pull towards the nominal posture, 1/s: slow next to the task (≈ 1 s time constant), so it
# only chooses among the arm's redundant postures and the free rotation about the vertical.
CENTERING_GAIN = 1.0
# Which components of the twist in the sponge-face frame E (ωx, ωy, ωz, vx, vy, vz) are tracked:
# everything but ωz, the rotation about the face normal.
TRACKED = np.array([True, True, False, True, True, True])


@dataclass
class DiffIkStep:
    """The outcome of one step: the commanded joint velocities (7,) rad/s and Drake's status."""

    v: np.ndarray
    status: DifferentialInverseKinematicsStatus

    @property
    def ok(self) -> bool:
        return self.status == DifferentialInverseKinematicsStatus.kSolutionFound


class SpongeDiffIk:
    """Differential IK for the sponge-face frame over the right arm's joints.

    plant: a finalized MultibodyPlant; arm_joints: the 7 revolute joints that move; frame_E: the tracked
    frame (the tool's "sponge_face"); dt: the step, s; q_nominal (7,): the null-space posture.
    Joint position limits are the plant's; velocity and acceleration limits are ±`velocity_limit`,
    ±`acceleration_limit` (``None`` for none).
    """

    def __init__(self, plant, arm_joints, frame_E, dt: float = 0.02, q_nominal=None, *,
                 velocity_limit: float = ARM_VELOCITY_LIMIT, acceleration_limit: float | None = ARM_ACCELERATION_LIMIT,
                 centering_gain: float = CENTERING_GAIN, tracked=TRACKED):
        if not dt > 0:
            raise ValueError(f"dt = {dt!r}; expected a positive time step in seconds")
        if not velocity_limit > 0:
            raise ValueError(f"velocity_limit = {velocity_limit!r}; expected a positive joint speed in rad/s")
        self.plant, self.frame_E, self.dt = plant, frame_E, float(dt)
        self.joints = list(arm_joints)
        n = len(self.joints)
        self.q_index = np.array([j.position_start() for j in self.joints])
        self.v_index = np.array([j.velocity_start() for j in self.joints])
        self.tracked = np.asarray(tracked, dtype=bool)
        if self.tracked.shape != (6,):
            raise ValueError(f"tracked has shape {self.tracked.shape}; expected (6,) flags for (ωx, ωy, ωz, vx, vy, vz)")
        lower = np.array([j.position_lower_limit() for j in self.joints])
        upper = np.array([j.position_upper_limit() for j in self.joints])
        self.q_limits = (lower, upper)
        p = DifferentialInverseKinematicsParameters(n, n)
        p.set_time_step(self.dt)
        p.set_joint_position_limits((lower, upper))
        p.set_joint_velocity_limits((np.full(n, -velocity_limit), np.full(n, velocity_limit)))
        if acceleration_limit is not None:
            p.set_joint_acceleration_limits((np.full(n, -acceleration_limit), np.full(n, acceleration_limit)))
        p.set_joint_centering_gain(centering_gain * np.eye(n))
        self.parameters = p
        self.set_nominal(np.zeros(n) if q_nominal is None else q_nominal)
        self._context = plant.CreateDefaultContext()

    def set_nominal(self, q_nominal) -> None:
        """The posture (7,) rad the null-space term pulls towards."""
        q_nominal = np.asarray(q_nominal, dtype=float)
        if q_nominal.shape != (len(self.joints),):
            raise ValueError(f"q_nominal has shape {q_nominal.shape}; expected ({len(self.joints)},) arm angles")
        self.parameters.set_nominal_joint_position(q_nominal)

    def velocities(self, plant_context, X_WE_desired: RigidTransform, v_current=None) -> DiffIkStep:
        """Arm velocities (7,) that move frame E towards `X_WE_desired` within one step `dt`.

        The arm state is read from `plant_context`; `v_current` (7,) (default: the context's arm
        velocities) enters the acceleration limit.
        """
        plant, world = self.plant, self.plant.world_frame()
        q = plant.GetPositions(plant_context)[self.q_index]
        if v_current is None:
            v_current = plant.GetVelocities(plant_context)[self.v_index]
        X_WE = self.frame_E.CalcPoseInWorld(plant_context)
        # The desired twist as Drake's own pose-tracking overload computes it, expressed in E.
        R_EW = X_WE.rotation().inverse()
        rot_err = (X_WE_desired.rotation() @ X_WE.rotation().inverse()).ToAngleAxis()
        w_W = rot_err.axis() * rot_err.angle() / self.dt
        v_W = (X_WE_desired.translation() - X_WE.translation()) / self.dt
        V_E = np.concatenate([R_EW @ w_W, R_EW @ v_W])
        J_W = plant.CalcJacobianSpatialVelocity(plant_context, JacobianWrtVariable.kV, self.frame_E, np.zeros(3),
                                                world, world)[:, self.v_index]
        J_E = np.vstack([R_EW.matrix() @ J_W[:3], R_EW.matrix() @ J_W[3:]])
        result = DoDifferentialInverseKinematics(q, np.asarray(v_current, float), V_E[self.tracked],
                                                 J_E[self.tracked], self.parameters)
        v = result.joint_velocities
        v = np.zeros(len(self.joints)) if v is None else np.asarray(v, float).reshape(-1)
        return DiffIkStep(v, result.status)

    def step(self, q, X_WE_desired: RigidTransform, v_current=None) -> tuple[np.ndarray, DiffIkStep]:
        """Kinematic step: from arm angles q (7,) towards `X_WE_desired`; returns (q_next (7,), step).

        q_next = q + v·dt stays within the joint limits (the QP's constraint; clipped against round-off).
        """
        q = np.asarray(q, dtype=float)
        if q.shape != (len(self.joints),):
            raise ValueError(f"q has shape {q.shape}; expected ({len(self.joints)},) arm angles")
        self.set_arm(self._context, q, np.zeros(len(q)) if v_current is None else v_current)
        out = self.velocities(self._context, X_WE_desired, v_current=v_current)
        return np.clip(q + out.v * self.dt, *self.q_limits), out

    def set_arm(self, plant_context, q, v=None) -> None:
        """Write arm angles q (7,) (and velocities v) into `plant_context`."""
        positions = self.plant.GetPositions(plant_context)
        positions[self.q_index] = q
        self.plant.SetPositions(plant_context, positions)
        if v is not None:
            velocities = self.plant.GetVelocities(plant_context)
            velocities[self.v_index] = v
            self.plant.SetVelocities(plant_context, velocities)

    def pose(self, q) -> RigidTransform:
        """X_WE of frame E at arm angles q (7,)."""
        self.set_arm(self._context, np.asarray(q, float))
        return self.frame_E.CalcPoseInWorld(self._context)

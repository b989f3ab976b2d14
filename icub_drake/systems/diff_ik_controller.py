"""`DiffIkController`: the arm's PD set-points from a desired sponge pose (Drake's differential IK).

Near the table the set-point follows ``X_WE_desired`` through `SpongeDiffIk` (Drake's
`DoDifferentialInverseKinematics`, position and tilt tracked, rotation about the vertical free, joint
position/velocity/acceleration limits on). The commanded angles are integrated from the previous command,
not from the measured angles, as a position-controlled robot's Cartesian controller does: the PD's lag is
then an error to measure, not a disturbance fed back into the IK.

Far from the table (``cartesian`` = 0) the set-point is ``q_desired`` itself, joint space; when a
joint-space segment starts where a Cartesian one left the arm elsewhere, the difference is blended out
over `blend` seconds, so the command never jumps.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import Value
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import BasicVector, LeafSystem

from icub_drake.robot.diff_ik import SpongeDiffIk
from icub_drake.robot.ik import PALM_DOWN

# Joint speed and acceleration limits of the closed loop, rad/s and rad/s². Measured: at 1.2 rad/s the
# IK lags 8–18 mm behind 20 cm wipes along x at a 12 cm/s mean (22 cm/s peak) speed; at 3 rad/s (172°/s)
# every test line tracks to 0.1 mm. The arm's PD then sets the real speed.
VELOCITY_LIMIT = 3.0
ACCELERATION_LIMIT = 100.0


class DiffIkController(LeafSystem):
    """Turns desired sponge poses into right-arm position commands at `period` (default 100 Hz).

    .. pydrake_system::

        name: DiffIkController
        input_ports:
        - X_WE_desired
        - q_desired
        - cartesian
        output_ports:
        - position_commanded

    ``X_WE_desired``: RigidTransform of the sponge face in the world; ``q_desired`` (7,) rad; ``cartesian``
    (1,) 1 to track the pose, 0 to follow q_desired; ``position_commanded`` (7,) rad.
    State: the command (7,), the blend offset (7,), the time the last joint-space segment began, the mode.
    """

    def __init__(self, plant, arm_joints, frame_E, q_initial: np.ndarray, period: float = 0.01, blend: float = 1.0,
                 q_nominal: np.ndarray | None = None, velocity_limit: float = VELOCITY_LIMIT,
                 acceleration_limit: float = ACCELERATION_LIMIT):
        super().__init__()
        if not period > 0:
            raise ValueError(f"period = {period!r}; expected a positive update period in seconds")
        self._ik = SpongeDiffIk(plant, arm_joints, frame_E, dt=period, q_nominal=q_nominal,
                                velocity_limit=velocity_limit, acceleration_limit=acceleration_limit)
        self._context = plant.CreateDefaultContext()
        self._blend = blend
        n = len(arm_joints)
        self._n = n
        q_initial = np.asarray(q_initial, dtype=float)
        if q_initial.shape != (n,):
            raise ValueError(f"q_initial has shape {q_initial.shape}; expected ({n},) arm angles")
        self._pose = self.DeclareAbstractInputPort("X_WE_desired", Value(RigidTransform(RotationMatrix(PALM_DOWN), [0, 0, 0])))
        self._q_desired = self.DeclareVectorInputPort("q_desired", BasicVector(n))
        self._mode = self.DeclareVectorInputPort("cartesian", BasicVector(1))
        # [q_cmd (n), v_cmd (n), offset (n), t_joint_start, last_mode]
        self._state = self.DeclareDiscreteState(np.r_[q_initial, np.zeros(n), np.zeros(n), 0.0, 0.0])
        self.DeclareVectorOutputPort("position_commanded", BasicVector(n), self._output, {self.xd_ticket()})
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)

    def set_command(self, context, q: np.ndarray) -> None:
        """Start from arm angles q (7,) (e.g. the arm's initial angles), at rest."""
        n = self._n
        context.SetDiscreteState(np.r_[np.asarray(q, float), np.zeros(2 * n), 0.0, 0.0])

    def _output(self, context, output):
        output.SetFromVector(context.get_discrete_state_vector().get_value()[: self._n])

    def _update(self, context, discrete_state):
        n, x = self._n, context.get_discrete_state_vector().get_value().copy()
        q_cmd, v_cmd, offset, t_joint, last_mode = x[:n], x[n:2 * n], x[2 * n:3 * n], x[3 * n], x[3 * n + 1]
        t = context.get_time()
        cartesian = self._mode.Eval(context)[0] > 0.5
        if cartesian:
            self._ik.set_arm(self._context, q_cmd, v_cmd)
            step = self._ik.velocities(self._context, self._pose.Eval(context), v_current=v_cmd)
            v_new = step.v
            q_new = np.clip(q_cmd + v_new * self._ik.dt, *self._ik.q_limits)
        else:
            q_des = self._q_desired.Eval(context)
            if last_mode > 0.5:  # entering joint space: remember where the arm was left
                offset, t_joint = q_cmd - q_des, t
            fade = 1.0 - np.clip((t - t_joint) / self._blend, 0.0, 1.0) if self._blend > 0 else 0.0
            q_new = q_des + fade * offset
            v_new = (q_new - q_cmd) / self._ik.dt
        discrete_state.get_mutable_vector().SetFromVector(np.r_[q_new, v_new, offset, t_joint, float(cartesian)])

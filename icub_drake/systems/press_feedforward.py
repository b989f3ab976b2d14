"""`PressFeedforward`: the arm torques Jᵀ·(0, 0, −F) that press the sponge face down with F newtons.

The iCub presses through its impedance interface: a force at the tool, mapped to joint torques by the
transposed Jacobian at the measured posture. Updated at `period` (default 100 Hz) and held in between:
the Jacobian changes little in 10 ms and a Python system costs ~0.3 ms a call.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import BasicVector, LeafSystem


class SimulationDiverged(RuntimeError):
    """The plant's state became non-finite (e.g. a contact blew up)."""


class PressFeedforward(LeafSystem):
    """``torque_feedforward`` (7,) N·m from ``press_force`` (1,) N and ``position_measured`` (7,) rad.

    .. pydrake_system::

        name: PressFeedforward
        input_ports:
        - press_force
        - position_measured
        output_ports:
        - torque_feedforward
    """

    def __init__(self, plant, arm_joints, frame_E, period: float = 0.01):
        super().__init__()
        self._plant, self._frame = plant, frame_E
        self._context = plant.CreateDefaultContext()
        self._q_index = [j.position_start() for j in arm_joints]
        self._v_index = [j.velocity_start() for j in arm_joints]
        n = len(arm_joints)
        self._force = self.DeclareVectorInputPort("press_force", BasicVector(1))
        self._q = self.DeclareVectorInputPort("position_measured", BasicVector(n))
        self._state = self.DeclareDiscreteState(n)
        self.DeclareStateOutputPort("torque_feedforward", self._state)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)

    def torques(self, q: np.ndarray, force: float) -> np.ndarray:
        """Jᵀ·(0, 0, −force) at arm angles q (7,) → (7,) N·m."""
        positions = self._plant.GetPositions(self._context)
        positions[self._q_index] = q
        self._plant.SetPositions(self._context, positions)
        world = self._plant.world_frame()
        J = self._plant.CalcJacobianTranslationalVelocity(
            self._context, JacobianWrtVariable.kV, self._frame, np.zeros(3), world, world)[:, self._v_index]
        return J.T @ np.array([0.0, 0.0, -force])

    def _update(self, context, discrete_state):
        force = self._force.Eval(context)[0]
        q = self._q.Eval(context)
        if not np.all(np.isfinite(q)):
            # Drake aborts the process on a non-finite SetPositions; a Python error lets the run end cleanly.
            raise SimulationDiverged(f"the measured arm angles are not finite at t = {context.get_time():.3f} s: {q}")
        tau = self.torques(q, force) if force > 0 else np.zeros(len(self._q_index))
        discrete_state.get_mutable_vector().SetFromVector(tau)

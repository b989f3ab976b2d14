"""`RemainingDirt`: what is still dirty, as a DirtSpec — the ink left on the table, the lentils on it.

It feeds the ground-truth frame estimator (`--frames truth`: the frames the teacher would choose for the
dirt as it is now, pass after pass) and the episode's metrics; nothing in the robot's own loop reads it.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import Value
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, LeafSystem

from icub_drake.dirt.ink import InkGrid
from icub_drake.dirt.spec import DirtSpec, Scribble

# A cell counts as dirty while it holds this much of a full pen line (a faint trace is not worth a pass).
INK_VISIBLE = 0.2


def remaining_wipe(grid: InkGrid, width: float = 0.006) -> DirtSpec | None:
    """The dirty cells of `grid` as a scribble (one 'stroke' through their centres), or None if clean."""
    rows, cols = np.nonzero(grid.amount >= INK_VISIBLE)
    if len(rows) < 2:
        return None
    xs, ys = grid.cell_centers()
    return DirtSpec("wipe", scribble=Scribble((np.c_[xs[cols], ys[rows]],), width))


def lentils_on_table(positions: np.ndarray, table_z: float, table_x_front: float) -> np.ndarray:
    """Mask (n,) of lentil positions (n, 3) resting on the table top (not fallen, not in the bin)."""
    positions = np.asarray(positions, float).reshape(-1, 3)
    return (positions[:, 2] > table_z - 0.005) & (positions[:, 2] < table_z + 0.02) & (positions[:, 0] < table_x_front)


class RemainingDirt(LeafSystem):
    """``dirt`` (a DirtSpec, or None when clean) from ``ink`` (ny·nx,) and ``body_poses``.

    .. pydrake_system::

        name: RemainingDirt
        input_ports:
        - ink
        - body_poses
        output_ports:
        - dirt

    task: the episode's task ("wipe" reads the ink, "sweep" the lentils); lentil_indices: body indices of
    the lentils in the plant's body_poses; table_z, table_x_front: the table top's height and front edge.
    """

    def __init__(self, task: str, grid: InkGrid, lentil_indices, table_z: float, table_x_front: float):
        super().__init__()
        self._task, self._grid = task, grid
        self._lentils = [int(i) for i in lentil_indices]
        self._z, self._x_front = table_z, table_x_front
        self._ink = self.DeclareVectorInputPort("ink", BasicVector(grid.amount.size))
        self._poses = self.DeclareAbstractInputPort("body_poses", Value([RigidTransform()]))
        self.DeclareAbstractOutputPort("dirt", lambda: Value[object](None), self._calc)

    def _calc(self, context, output):
        if self._task == "wipe":
            amount = self._ink.Eval(context).reshape(self._grid.amount.shape).astype(np.float32)
            spec = remaining_wipe(InkGrid(amount, self._grid.x0, self._grid.y0, self._grid.cell))
        else:
            poses = self._poses.Eval(context)
            p = np.array([poses[i].translation() for i in self._lentils]).reshape(-1, 3)
            on = lentils_on_table(p, self._z, self._x_front)
            spec = DirtSpec("sweep", lentils=p[on, :2]) if on.any() else None
        output.set_value(spec)

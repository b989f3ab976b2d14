"""RemainingDirt alone: fixed ink and fixed body poses in, the dirt still on the table out."""

import numpy as np
from pydrake.math import RigidTransform

from icub_drake.dirt.ink import InkGrid
from icub_drake.systems.remaining_dirt import INK_VISIBLE, RemainingDirt

TABLE_Z, FRONT = -0.03, -0.15


def evaluate(system, ink=None, poses=None):
    context = system.CreateDefaultContext()
    system.GetInputPort("ink").FixValue(context, np.zeros(system.GetInputPort("ink").size()) if ink is None else ink)
    system.GetInputPort("body_poses").FixValue(context, poses or [RigidTransform()])
    return system.GetOutputPort("dirt").Eval(context)


def test_a_wipe_keeps_the_cells_still_visibly_inked():
    grid = InkGrid.empty()
    system = RemainingDirt("wipe", grid, [], TABLE_Z, FRONT)
    amount = np.zeros_like(grid.amount)
    amount[10, 20:25] = 1.0  # five cells of a full line
    amount[30, 40] = INK_VISIBLE * 0.9  # a faint trace: clean enough
    spec = evaluate(system, ink=amount.ravel())
    xs, ys = grid.cell_centers()
    points = spec.scribble.strokes[0]
    assert spec.task == "wipe" and len(points) == 5
    np.testing.assert_allclose(points, np.c_[xs[20:25], np.full(5, ys[10])])
    amount[10, 20:25] = INK_VISIBLE * 0.9
    assert evaluate(system, ink=amount.ravel()) is None


def test_a_sweep_keeps_the_lentils_on_the_table_only():
    on_table = [-0.22, 0.10, TABLE_Z + 0.002]
    in_bin = [-0.13, 0.15, TABLE_Z - 0.15]
    past_edge = [-0.14, 0.20, TABLE_Z + 0.002]  # over the bin, falling
    poses = [RigidTransform()] + [RigidTransform(p) for p in (on_table, in_bin, past_edge)]
    system = RemainingDirt("sweep", InkGrid.empty(), [1, 2, 3], TABLE_Z, FRONT)
    spec = evaluate(system, poses=poses)
    assert spec.task == "sweep"
    np.testing.assert_allclose(spec.lentils, [on_table[:2]])
    assert evaluate(system, poses=[RigidTransform()] + [RigidTransform(p) for p in (in_bin, in_bin, past_edge)]) is None

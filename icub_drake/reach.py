"""Where each of the iCub's arms reaches the table with the sponge flat (pure numpy): one map for the teacher
that plans within it and the trajectory source that keeps the robot's set-points inside it.

Measured for the right arm with `robot.ik.sponge_ik` over the table (`experiments/reach/edge_reach.py` maps
the table's edge), then taken a little inside what was found. The left arm's map is the right's mirrored
through y = 0 (`icub_drake.learning.mirror`; the arms mirror each other at equal joint angles), which
`tests/robot/test_left_arm_reach.py` checks with the left arm's own IK. Every function takes the `arm`
("right", the default, or "left"). Root frame: x backward, y to the robot's right, z up.
"""

from __future__ import annotations

import numpy as np

from icub_drake.config import check_arm

SPONGE_HALF = np.array([0.025, 0.065])  # m, half the face along the hand's x (fingers) and y
# Sponge yaw (about +z, 0 = palm down, fingers forward) that the right arm takes flat on the table,
# measured with sponge_ik over the reachable region: 0 on the right, up to ~50° near the robot on the
# left (`yaw_range`: the left arm's is its mirror, −55° … 10°).
YAW_RANGE = np.deg2rad([-10.0, 55.0])
TABLE_EDGE_X = -0.15

# Where the sponge face reaches the table flat (sponge_ik maps, 1 cm inside what was found): x range and
# y bounds interpolated over x. Lifted, the arm cannot reach the front: see `reachable`.
CONTACT_X = (-0.29, -0.175)
# How far towards the robot the flat sponge's centre reaches at the table's front edge, over y (sponge_ik,
# 5 mm inside what was found; `CONTACT_X[1]` where that is less). In the middle the wrist turns the sponge
# by 70-80° and the centre stops 2.5 cm short of the edge; on the right (y ≥ 0.18), turned by ~30°, the
# centre passes over the edge, so the sponge's leading side pushes what it carries over it into the bin.
_EDGE_Y = np.array([0.0, 0.02, 0.04, 0.06, 0.14, 0.16, 0.18, 0.20, 0.22, 0.24, 0.26])
_EDGE_X = np.array([-0.145, -0.16, -0.17, -0.175, -0.175, -0.17, -0.16, -0.14, -0.135, -0.14, -0.145])
_YB_X = np.array([-0.29, -0.27, -0.25, -0.175])
_YB_LO = np.array([0.03, -0.01, -0.03, -0.03])
_YB_HI = np.array([0.19, 0.23, 0.27, 0.27])
# (height above table, largest reachable x): near the robot the flat sponge cannot be lifted far.
_LIFT_X = ((0.003, -0.175), (0.013, -0.185), (0.04, -0.205))
LIFTED_MIN_X = -0.295
# (heights above the table, how much less than `edge_reach_x` the lifted centre reaches there).
_EDGE_LIFT = ((0.003, 0.013, 0.04), (0.0, 0.02, 0.04))


def _own(y, arm: str):
    """Root y as the right arm's map reads it: the left arm's is the mirror image."""
    return np.asarray(y, dtype=float) * (1.0 if check_arm(arm) == "right" else -1.0)


def yaw_range(arm: str = "right") -> np.ndarray:
    """(2,) the sponge yaws (rad, about +z) the arm takes flat on the table, low to high."""
    return YAW_RANGE.copy() if check_arm(arm) == "right" else -YAW_RANGE[::-1]


def edge_reach_x(y, arm: str = "right") -> np.ndarray:
    """The largest x (m) the flat sponge's centre reaches on the table at root y (any shape)."""
    return np.interp(_own(y, arm), _EDGE_Y, _EDGE_X)


def y_bounds(x, arm: str = "right") -> tuple[np.ndarray, np.ndarray]:
    """Reachable y interval of the flat sponge at root x (any shape)."""
    lo, hi = np.interp(x, _YB_X, _YB_LO), np.interp(x, _YB_X, _YB_HI)
    return (lo, hi) if check_arm(arm) == "right" else (-hi, -lo)


def reachable(p, table_z: float, arm: str = "right") -> np.ndarray:
    """(n,) bool: sponge-face points p (n, 3) the arm reaches with the face flat."""
    p = np.atleast_2d(np.asarray(p, dtype=float))
    h = p[:, 2] - table_z
    lo, hi = y_bounds(p[:, 0], arm)
    ok = (p[:, 1] >= lo) & (p[:, 1] <= hi) & (h >= -0.005) & (h <= _LIFT_X[-1][0])
    x_max = np.select([h <= lim for lim, _ in _LIFT_X], [x for _, x in _LIFT_X], -np.inf)
    # Where the arm reaches the edge (the right), it also lifts the sponge closer to it.
    x_max = np.maximum(x_max, edge_reach_x(p[:, 1], arm) - np.interp(h, *_EDGE_LIFT))
    x_min = np.where(h <= _LIFT_X[0][0], CONTACT_X[0], LIFTED_MIN_X)
    return ok & (p[:, 0] <= x_max) & (p[:, 0] >= x_min)


def clip_to_contact(xy, margin: float = 0.005, front_margin: float | None = None, edge: bool = False,
                    arm: str = "right") -> np.ndarray:
    """Table points (n, 2) moved into the flat-reachable region shrunk by `margin` (along x, then y).

    The margin leaves room for the strokes' lateral jitter; `front_margin` (default `margin`) is the one
    at the robot side, 0 for a sweep's end at the table edge. The robot side is `CONTACT_X[1]`, or with
    `edge` the whole reach towards the robot (`edge_reach_x`: past the table's edge on the right)."""
    xy = np.atleast_2d(np.asarray(xy, dtype=float)).copy()
    front = margin if front_margin is None else front_margin
    x_max = np.maximum(edge_reach_x(xy[:, 1], arm), CONTACT_X[1]) if edge else CONTACT_X[1]
    xy[:, 0] = np.clip(xy[:, 0], CONTACT_X[0] + margin, x_max - front)
    lo, hi = y_bounds(xy[:, 0], arm)
    xy[:, 1] = np.clip(xy[:, 1], lo + margin, hi - margin)
    return xy


def sponge_reach(direction, arm: str = "right") -> float:
    """The sponge's smallest half-extent (m) along a table direction (2,), over the arm's `yaw_range`."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    psi = np.linspace(*yaw_range(arm), 27)
    e_x = np.stack([-np.cos(psi), -np.sin(psi)], 1)  # the hand's x (5 cm side) at yaw psi
    e_y = np.stack([-np.sin(psi), np.cos(psi)], 1)  # the hand's y (13 cm side)
    return float(np.min(SPONGE_HALF[0] * np.abs(e_x @ d) + SPONGE_HALF[1] * np.abs(e_y @ d)))

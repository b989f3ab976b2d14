"""`LentilRest`: lentils lying still away from the sponge are locked, so that the contact solver skips them.

Each lentil is a free body touching the world through three point contacts, and the solver pays for
every one at every 2 ms step whether the lentil moves or not: 30 lentils lying in the bin made a 40-lentil
scene twice as slow to step. Physics engines made for many bodies deactivate ("sleep") the ones at rest;
here a lentil is locked (Drake's `Joint::Lock`: its velocities are held at zero and it leaves the
solver's problem) while it lies still — slower than `REST_SPEED` and `REST_SPIN` — and farther than
`WAKE_DISTANCE` from every sponge's box and `NEIGHBOUR` from any lentil that moves; it is unlocked as soon
as either comes nearer. Between two updates (20 ms, the runner's sampling) the sponge moves 2–3 mm at
the path's speed and a pushed lentil well under a centimetre, so nothing reaches a locked lentil
unwoken; a falling lentil may land on one lying in the bin, which is as fixed as a lentil at rest is.
"""

from __future__ import annotations

import numpy as np

REST_SPEED = 0.002  # m/s
REST_SPIN = 1.0  # rad/s
WAKE_DISTANCE = 0.03  # m from the sponge's box
NEIGHBOUR = 0.015  # m from a moving lentil's centre
SPONGE_HALF = np.array([0.025, 0.065, 0.03])  # the sponge box's half extents in its frame (sponge_tool.urdf)


class LentilRest:
    """Locks and unlocks the lentils of `station` (its ``lentils`` bodies) in a root context: `update(plant_context)`."""

    def __init__(self, station):
        plant = station.plant
        self._plant = plant
        # Every working arm's sponge wakes the lentils near it.
        self._sponges = [plant.GetBodyByName("sponge", arm.tool_instance) for arm in station.robot.arms.values()]
        by_child = {plant.get_joint(j).child_body().index(): plant.get_joint(j) for j in plant.GetJointIndices()}
        self._joints = [by_child[b.index()] for b in station.lentils]
        self._q = np.array([b.floating_positions_start() for b in station.lentils], dtype=int)  # qw qx qy qz x y z
        self._v = np.array([b.floating_velocities_start_in_v() for b in station.lentils], dtype=int)  # wx wy wz vx vy vz

    def __len__(self) -> int:
        return len(self._joints)

    def locked(self, plant_context) -> np.ndarray:
        """(n,) bool: which lentils are locked now."""
        return np.array([j.is_locked(plant_context) for j in self._joints], dtype=bool)

    def update(self, plant_context) -> None:
        if not self._joints:
            return
        plant = self._plant
        q, v = plant.GetPositions(plant_context), plant.GetVelocities(plant_context)
        p = q[self._q[:, None] + np.arange(4, 7)]  # (n, 3) positions
        spin = np.linalg.norm(v[self._v[:, None] + np.arange(0, 3)], axis=1)
        speed = np.linalg.norm(v[self._v[:, None] + np.arange(3, 6)], axis=1)
        to_sponge = np.full(len(p), np.inf)
        for sponge in self._sponges:
            X = plant.EvalBodyPoseInWorld(plant_context, sponge)
            local = (p - X.translation()) @ X.rotation().matrix()
            to_sponge = np.minimum(to_sponge, np.linalg.norm(np.maximum(np.abs(local) - SPONGE_HALF, 0.0), axis=1))
        locked = self.locked(plant_context)
        moving = ~locked & ((speed > REST_SPEED) | (spin > REST_SPIN))
        near_moving = np.zeros(len(p), dtype=bool)
        if moving.any():
            d = np.linalg.norm(p[:, None, :] - p[None, moving, :], axis=2)
            near_moving = (d < NEIGHBOUR).sum(axis=1) > moving.astype(int)  # a moving lentil other than itself
        disturbed = (to_sponge < WAKE_DISTANCE) | near_moving
        for i in np.flatnonzero(locked & disturbed):
            self._joints[i].Unlock(plant_context)
        for i in np.flatnonzero(~locked & ~moving & ~disturbed):
            self._joints[i].Lock(plant_context)

"""Synthetic wipe-like demonstrations, for the Fig. 4 study and tests until the real dataset exists.

A demonstration is a recording at 100 Hz: the hand comes down onto the table, wipes along a gently
curved path of 15-30 cm with a sideways zig-zag (4 strokes), and lifts off. Start point, heading,
curvature, length and stroke amplitude vary per demonstration; recordings go through the paper's
post-processing (:mod:`icub_drake.learning.postprocess`) exactly as recorded ones will, so the data
and frames come out the way the model will see real ones.
"""

from __future__ import annotations

import numpy as np

from .postprocess import N_STEPS, process_recording
from .task_frames import task_frames

RATE_HZ = 100.0
N_STROKES = 4  # sideways oscillations per wipe
# Workspace on the table in the robot root frame (metres): in front of and to the right of the robot.
X_RANGE = (-0.40, -0.25)
Y_RANGE = (0.0, 0.20)


def make_wipe_recording(rng, table_height=0.0, noise=0.001, amplitude=(0.01, 0.03)):
    """One recording: times (n_samples,) seconds, positions (n_samples, 3) metres.

    amplitude: (low, high) range of the sideways stroke amplitude in metres; (0, 0) gives a plain arc.
    """
    start = np.array([rng.uniform(*X_RANGE), rng.uniform(*Y_RANGE)])
    heading = rng.uniform(-np.pi, np.pi)
    curvature = rng.uniform(-2.0, 2.0)  # heading change in radians over the wipe
    length = rng.uniform(0.15, 0.30)
    amplitude = rng.uniform(*amplitude)
    duration = rng.uniform(1.5, 3.0)

    n_contact = int(duration * RATE_HZ)
    s = np.linspace(0.0, 1.0, n_contact)
    angle = heading + curvature * s
    ds = length / (n_contact - 1)
    centre = start + np.vstack([[0.0, 0.0], np.cumsum(ds * np.column_stack([np.cos(angle), np.sin(angle)])[:-1], 0)])
    normal = np.column_stack([-np.sin(angle), np.cos(angle)])
    xy = centre + amplitude * np.sin(2 * np.pi * N_STROKES * s)[:, None] * normal
    xy += rng.normal(0.0, noise, xy.shape)
    z = table_height + np.abs(rng.normal(0.0, min(noise, 0.002), n_contact))

    # 0.5 s approach from 6 cm above the first contact point, 0.5 s lift above the last one.
    n_move = int(0.5 * RATE_HZ)
    ramp = np.linspace(1.0, 0.0, n_move + 1)[:-1]
    approach = np.column_stack([np.repeat(xy[:1], n_move, 0), table_height + 0.02 + 0.04 * ramp])
    lift = np.column_stack([np.repeat(xy[-1:], n_move, 0), table_height + 0.02 + 0.04 * ramp[::-1]])
    positions = np.vstack([approach, np.column_stack([xy, z]), lift])
    times = np.arange(positions.shape[0]) / RATE_HZ
    return times, positions


def make_wipe_demos(n_demos, n_steps=N_STEPS, random_state=None, table_height=0.0, noise=0.001, amplitude=(0.01, 0.03)):
    """Post-processed synthetic demonstrations with their 4 frames (root, initial, intermediate, final).

    Returns X (n_demos, n_steps, 4) as [t, x, y, z], A (n_demos, 4, 4, 4), b (n_demos, 4, 4).
    """
    rng = np.random.default_rng(random_state)
    X = np.empty((n_demos, n_steps, 4))
    poses = np.empty((n_demos, 3, 3))
    for n in range(n_demos):
        times, positions = make_wipe_recording(rng, table_height, noise, amplitude)
        X[n], poses[n] = process_recording(times, positions, table_height, n_steps=n_steps)
    A, b = task_frames(poses, z=table_height)
    return X, A, b

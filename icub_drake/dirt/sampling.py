"""Random dirt from a seed: marker scribbles and lentil clusters, always inside the cleanable workspace."""

from __future__ import annotations

import numpy as np

from icub_drake.dirt.spec import LENTIL_DIAMETER, WORKSPACE, DirtSpec, Scribble, Workspace

__all__ = ["LENTIL_DIAMETER", "has_room", "sample_dirt", "sample_lentils", "sample_scribble"]
_STEP = 0.002  # m between stroke vertices


def _stroke(rng: np.random.Generator, start: np.ndarray, length: float, workspace: Workspace) -> np.ndarray:
    """A smooth random curve of `length` m from `start`: heading driven by a smoothed random curvature.

    Where it would leave the workspace, the heading turns back in (a person keeps the pen on the table).
    """
    n = max(2, int(length / _STEP))
    # Curvature (1/m): a few random sinusoids, from gentle arcs to the tight turns of a squiggle.
    s = np.arange(n) * _STEP
    kappa = np.zeros(n)
    for _ in range(3):
        wavelength = rng.uniform(0.02, 0.15)
        kappa += rng.uniform(0, 60.0) * np.sin(2 * np.pi * s / wavelength + rng.uniform(0, 2 * np.pi))
    heading = rng.uniform(-np.pi, np.pi)
    points = [start]
    for k in range(1, n):
        heading += kappa[k] * _STEP
        nxt = points[-1] + _STEP * np.array([np.cos(heading), np.sin(heading)])
        if not workspace.contains(nxt)[0]:
            # Turn towards the workspace centre and take the step from there.
            to_center = workspace.center - points[-1]
            heading = np.arctan2(to_center[1], to_center[0]) + rng.uniform(-0.5, 0.5)
            nxt = points[-1] + _STEP * np.array([np.cos(heading), np.sin(heading)])
            # In a corner the turned step can still leave by a fraction of a millimetre: stay inside, as
            # the spec's loader requires of every point.
            nxt = np.clip(nxt, [workspace.x[0], workspace.y[0]], [workspace.x[1], workspace.y[1]])
        points.append(nxt)
    return np.array(points)


def sample_scribble(rng: np.random.Generator, workspace: Workspace = WORKSPACE) -> DirtSpec:
    """1–3 strokes of red marker, 5–8 mm wide, 3–20 cm each, around one spot of the workspace."""
    width = rng.uniform(0.005, 0.008)
    center = np.array([rng.uniform(*workspace.x), rng.uniform(*workspace.y)])
    strokes = []
    for _ in range(rng.integers(1, 4)):
        start = np.clip(center + rng.normal(0, 0.015, 2), [workspace.x[0], workspace.y[0]], [workspace.x[1], workspace.y[1]])
        strokes.append(_stroke(rng, start, rng.uniform(0.03, 0.20), workspace))
    return DirtSpec("wipe", scribble=Scribble(tuple(strokes), float(width)))


def has_room(placed, p) -> bool:
    """Whether a lentil centred at p (2,) keeps clear of the lentils `placed` (list of (2,)): lentils are
    bodies, and two overlapping discs would start the simulation in deep contact."""
    return not placed or float(np.min(np.linalg.norm(np.asarray(placed) - p, axis=1))) >= LENTIL_DIAMETER * 1.05


def sample_lentils(rng: np.random.Generator, workspace: Workspace = WORKSPACE) -> DirtSpec:
    """20–60 lentils in 1–3 clusters (Gaussian, 0.8–2.5 cm spread), never overlapping, inside the workspace."""
    n_lentils = int(rng.integers(20, 61))
    n_clusters = int(rng.integers(1, 4))
    # Clusters near each other, as a handful dropped on the table.
    main = np.array([rng.uniform(*workspace.x), rng.uniform(*workspace.y)])
    centers = [main] + [main + rng.normal(0, 0.03, 2) for _ in range(n_clusters - 1)]
    spreads = rng.uniform(0.008, 0.025, n_clusters)
    placed: list[np.ndarray] = []
    attempts = 0
    while len(placed) < n_lentils:
        attempts += 1
        if attempts > 50 * n_lentils:  # a cluster pressed into a corner: spread it more
            spreads *= 1.2
            attempts = 0
        k = rng.integers(n_clusters)
        p = centers[k] + rng.normal(0, spreads[k], 2)
        if not workspace.contains(p)[0]:
            continue
        if has_room(placed, p):
            placed.append(p)
    return DirtSpec("sweep", lentils=np.array(placed))


def sample_dirt(rng: np.random.Generator, task: str, workspace: Workspace = WORKSPACE) -> DirtSpec:
    if task == "wipe":
        return sample_scribble(rng, workspace)
    if task == "sweep":
        return sample_lentils(rng, workspace)
    raise ValueError(f"task must be 'wipe' or 'sweep', got {task!r}")

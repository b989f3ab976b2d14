"""Random dirt from a seed: marker scribbles and lentil layouts, always inside the cleanable workspace."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from icub_drake.dirt.spec import LENTIL_DIAMETER, WORKSPACE, DirtSpec, Scribble, Workspace, dirt_from_dict, load_dirt_spec

__all__ = ["LENTIL_DIAMETER", "LENTIL_LAYOUTS", "as_dirt_spec", "episode_dirt", "has_room", "jittered", "sample_dirt",
           "sample_lentils", "sample_scribble"]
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


def has_room(placed, p, gap: float = LENTIL_DIAMETER * 1.05) -> bool:
    """Whether a lentil centred at p (2,) lies at least `gap` (m, centre to centre) from the lentils
    `placed` (list of (2,)): lentils are bodies, and two overlapping discs would start the simulation in
    deep contact."""
    return not placed or float(np.min(np.linalg.norm(np.asarray(placed) - p, axis=1))) >= gap


def jittered(spec: DirtSpec, rng: np.random.Generator, jitter: float, workspace: Workspace = WORKSPACE) -> DirtSpec:
    """A copy of the sweep `spec` with each lentil moved by up to ±`jitter` m in x and y (uniform), kept
    inside `workspace` and a lentil's width apart, and checked as a user's spec would be: one episode of
    a layout is one draw, and copies a few millimetres apart show its spread. A copy with a lentil left no
    room is drawn again (ValueError after 20)."""
    lentils = np.asarray(spec.lentils, dtype=float)
    for _ in range(20):
        placed: list[np.ndarray] = []
        for p in lentils:
            for _ in range(200):
                q = p + rng.uniform(-jitter, jitter, 2)
                if workspace.contains(q)[0] and has_room(placed, q):
                    placed.append(q)
                    break
            else:
                break
        if len(placed) == len(lentils):
            return dirt_from_dict(dataclasses.replace(spec, lentils=np.array(placed)).to_dict(), workspace)
    raise ValueError(f"no room to move {len(lentils)} lentils by up to {jitter * 1e3:g} mm; expected a smaller jitter")


# What people leave on a table, and what a pass leaves: the shares of the lentil layouts `sample_lentils`
# draws. A network that has seen only compact clusters reads small groups as a scribble and aims between
# two clusters (docs/2026-12-17-tables-unlike-the-sampler.md).
LENTIL_LAYOUTS = {"clusters": 0.5, "apart": 0.15, "groups": 0.15, "strays": 0.1, "line": 0.1}


def _place(n: int, draw, workspace: Workspace, placed=None, gap: float = LENTIL_DIAMETER * 1.05) -> list[np.ndarray]:
    """`placed` (a new list if None) filled up to `n` lentils from `draw()` (2,) that fall inside
    `workspace` at least `gap` from each other; gives up quietly after 50·n draws (a layout pressed into
    a corner holds fewer)."""
    placed = [] if placed is None else placed
    for _ in range(50 * n):
        if len(placed) >= n:
            break
        p = draw()
        if workspace.contains(p)[0] and has_room(placed, p, gap):
            placed.append(p)
    return placed


def _uniform(rng, workspace: Workspace) -> np.ndarray:
    return np.array([rng.uniform(*workspace.x), rng.uniform(*workspace.y)])


def _clusters(rng, workspace: Workspace) -> list[np.ndarray]:
    """20–60 lentils in 1–3 Gaussian clusters (0.8–2.5 cm spread) near each other, as a handful dropped."""
    n_lentils = int(rng.integers(20, 61))
    n_clusters = int(rng.integers(1, 4))
    main = _uniform(rng, workspace)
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
        if workspace.contains(p)[0] and has_room(placed, p):
            placed.append(p)
    return placed


def _apart(rng, workspace: Workspace) -> list[np.ndarray]:
    """Two clusters of 8–25 lentils (0.5–1.5 cm spread) at least 10 cm apart."""
    a = _uniform(rng, workspace)
    b = a
    for _ in range(100):  # in a workspace too small for 10 cm, the farthest of the draws
        candidate = _uniform(rng, workspace)
        if np.linalg.norm(candidate - a) > np.linalg.norm(b - a):
            b = candidate
        if np.linalg.norm(b - a) >= 0.10:
            break
    placed: list[np.ndarray] = []
    for c in (a, b):
        spread = rng.uniform(0.005, 0.015)
        _place(len(placed) + int(rng.integers(8, 26)), lambda c=c, s=spread: c + rng.normal(0, s, 2), workspace, placed)
    return placed


def _groups(rng, workspace: Workspace) -> list[np.ndarray]:
    """2–4 small groups of 3–8 lentils (0.3–1 cm spread), each near a corner of the workspace half the time."""
    placed: list[np.ndarray] = []
    corners = [np.array([x, y]) for x in workspace.x for y in workspace.y]
    for _ in range(int(rng.integers(2, 5))):
        if rng.random() < 0.5:
            c = corners[rng.integers(4)] + rng.uniform(-0.015, 0.015, 2)
            c = np.clip(c, [workspace.x[0] + 0.005, workspace.y[0] + 0.005], [workspace.x[1] - 0.005, workspace.y[1] - 0.005])
        else:
            c = _uniform(rng, workspace)
        spread = rng.uniform(0.003, 0.01)
        _place(len(placed) + int(rng.integers(3, 9)), lambda c=c, s=spread: c + rng.normal(0, s, 2), workspace, placed)
    return placed


def _strays(rng, workspace: Workspace) -> list[np.ndarray]:
    """8–25 lentils scattered singly, at least 1.5 cm apart, over 40–100 % of the workspace's extent."""
    fx, fy = rng.uniform(0.4, 1.0, 2)
    wx, wy = fx * (workspace.x[1] - workspace.x[0]), fy * (workspace.y[1] - workspace.y[0])
    x0, y0 = rng.uniform(workspace.x[0], workspace.x[1] - wx), rng.uniform(workspace.y[0], workspace.y[1] - wy)
    sub = Workspace(x=(x0, x0 + wx), y=(y0, y0 + wy))
    return _place(int(rng.integers(8, 26)), lambda: _uniform(rng, sub), sub, gap=0.015)


def _line(rng, workspace: Workspace) -> list[np.ndarray]:
    """Up to 30 lentils along a segment in any direction, 8–22 cm long where the workspace holds it, 1 mm of
    scatter."""
    h = rng.uniform(0, np.pi)
    u = np.array([np.cos(h), np.sin(h)])
    m = 0.004  # m: the line's ends this far inside, so that the scatter keeps its lentils in the workspace
    size = np.array([workspace.x[1] - workspace.x[0], workspace.y[1] - workspace.y[0]]) - 2 * m
    # As long as drawn, but no longer than the workspace holds in that direction.
    length = min(rng.uniform(0.08, 0.22), float(np.min(size / np.maximum(np.abs(u), 1e-9))))
    half = 0.5 * length * np.abs(u) + m
    c = np.array([rng.uniform(workspace.x[0] + half[0], workspace.x[1] - half[0]),
                  rng.uniform(workspace.y[0] + half[1], workspace.y[1] - half[1])])
    n = min(int(rng.integers(10, 31)), int(length / (1.5 * LENTIL_DIAMETER)) + 1)  # a short line holds fewer
    placed: list[np.ndarray] = []
    for t in np.linspace(-0.5, 0.5, n):
        p = c + t * length * u + rng.normal(0, 0.001, 2)
        if workspace.contains(p)[0] and has_room(placed, p):
            placed.append(p)
    return placed


_LAYOUT_MAKERS = {"clusters": _clusters, "apart": _apart, "groups": _groups, "strays": _strays, "line": _line}


def sample_lentils(rng: np.random.Generator, workspace: Workspace = WORKSPACE, layout: str | None = None) -> DirtSpec:
    """Lentils inside the workspace, never overlapping, in one of `LENTIL_LAYOUTS` (drawn with its share
    unless `layout` names one): clusters, two clusters apart, small groups, strays or a line.
    The layout's name is kept in ``spec.meta["layout"]``."""
    if layout is None:
        names = list(LENTIL_LAYOUTS)
        layout = names[int(rng.choice(len(names), p=list(LENTIL_LAYOUTS.values())))]
    if layout not in _LAYOUT_MAKERS:
        raise ValueError(f"layout must be one of {sorted(_LAYOUT_MAKERS)}, got {layout!r}")
    placed = _LAYOUT_MAKERS[layout](rng, workspace)
    return DirtSpec("sweep", lentils=np.array(placed), meta={"layout": layout})


def sample_dirt(rng: np.random.Generator, task: str, workspace: Workspace = WORKSPACE) -> DirtSpec:
    if task == "wipe":
        return sample_scribble(rng, workspace)
    if task == "sweep":
        return sample_lentils(rng, workspace)
    raise ValueError(f"task must be 'wipe' or 'sweep', got {task!r}")


def as_dirt_spec(dirt, workspace: Workspace = WORKSPACE) -> DirtSpec:
    """A DirtSpec from a DirtSpec, a dict in the dirt-spec format or a JSON path (checked alike, inside
    `workspace`)."""
    if isinstance(dirt, DirtSpec):
        return dirt
    if isinstance(dirt, dict):
        return dirt_from_dict(dirt, workspace)
    if isinstance(dirt, (str, Path)):
        return load_dirt_spec(dirt, workspace)
    raise TypeError(f"dirt = {dirt!r}; expected a DirtSpec, a dict in the dirt-spec format or a path")


def episode_dirt(task: str, dirt=None, seed: int = 0, name: str = "dirt", task_name: str = "task",
                 arms=("right",)) -> DirtSpec:
    """The dirt of an episode of `task`: `dirt` (see `as_dirt_spec`) when given, which must be of that task,
    else sampled from `seed`. `name` and `task_name` are what an error calls the two (the CLI's flags).
    Where both arms work (`arms`), the dirt lies anywhere across the whole table (`dirt.whole_table`)."""
    whole = len(arms) > 1
    if whole:
        from icub_drake.dirt.whole_table import WHOLE_TABLE, sample_whole_table
    if dirt is None:
        rng = np.random.default_rng(seed)
        return sample_whole_table(rng, task) if whole else sample_dirt(rng, task)
    spec = as_dirt_spec(dirt, WHOLE_TABLE) if whole else as_dirt_spec(dirt)
    if spec.task != task:
        raise ValueError(f"{name} holds a {spec.task!r} spec but {task_name} is {task!r}")
    return spec

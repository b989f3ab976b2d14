"""The dirt spec: the one way a user hands the simulator a dirty table (JSON, docs/design.md).

Positions are in the robot root frame, metres, on the table plane::

    {"task": "wipe",  "scribble": {"strokes": [[[-0.22, 0.05], [-0.20, 0.09], ...], ...], "width": 0.006}}
    {"task": "sweep", "lentils": [[-0.21, 0.12], [-0.215, 0.125], ...]}

A scribble may say ``"amount": 0.4`` (default 1): how much of a full pen line is left, for a scribble
faded by earlier wiping.

A sweep's leftovers (``"meta": {"partly_cleaned": true}``) may lie between the workspace and the table's
edge, and a little past the workspace in +y, where a pass pushes the lentils it does not get into the bin.
The lentils an earlier pass got into the bin may be given as ``"binned": [[x, y], ...]``: they lie on the
bin's bottom, in the eye's view, and are not dirt (the station checks they lie inside its bin).

Dirt outside the workspace the robot can clean is an error (never silently clipped): a spec file is a
statement of the experiment, and moving its dirt would change the experiment without saying so.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from icub_drake.tasks import TASKS

LENTIL_DIAMETER = 0.005  # m (models/urdf/lentil.urdf)
# Each lentil is a free body of the simulation, which slows with their number (40 run at about a third of
# real time on a 2-core machine; the sampler draws 20-60), and a sponge pushes a layer, not a heap.
MAX_LENTILS = 150
# Vertices over all strokes: the scribble is rasterised segment by segment (the sampler's have < 300).
MAX_STROKE_POINTS = 20000
# Below this a scribble is not dirt: a hundredth of a pen line, far fainter than the eye's clean-table
# check sees (it sees 0.02 of a line, not 0.015), so an episode on it would start "clean".
MIN_INK_AMOUNT = 0.01


class DirtSpecError(ValueError):
    """A dirt spec that is malformed, empty or outside the cleanable workspace."""


@dataclass(frozen=True)
class Workspace:
    """An axis-aligned rectangle on the table, root frame, metres."""

    x: tuple[float, float]
    y: tuple[float, float]

    def contains(self, points: np.ndarray) -> np.ndarray:
        """(n,) bool for points (n, 2)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        return (p[:, 0] >= self.x[0]) & (p[:, 0] <= self.x[1]) & (p[:, 1] >= self.y[0]) & (p[:, 1] <= self.y[1])

    @property
    def center(self) -> np.ndarray:
        return np.array([np.mean(self.x), np.mean(self.y)])


# Where the sponge centre reaches the table flat-faced (README, "Workspace of the sponge"), kept 1 cm
# inside that region and above y = 0.03, where the wrist must turn the sponge by more than ~25° about the
# vertical to reach: dirt here can be wiped or swept by the robot.
WORKSPACE = Workspace(x=(-0.27, -0.19), y=(0.03, 0.25))
# A sweep pushes the lentils it does not get into the bin up to the table's edge (x = −0.15): a spec
# marked ``"meta": {"partly_cleaned": true}`` may hold lentils up to this x (a lentil's half-width inside).
PUSHED_X_MAX = -0.153
PUSHED_Y_MAX = 0.30  # and up to this y: a slide along the edge carries them past the workspace, to where the sponge's end still reaches


@dataclass(frozen=True)
class Scribble:
    """Marker strokes: each stroke (n_points, 2) a polyline on the table; `width` the pen width, m;
    `amount` the ink left in (0, 1] of a full line (a scribble faded by wiping)."""

    strokes: tuple[np.ndarray, ...]
    width: float = 0.006
    amount: float = 1.0


@dataclass(frozen=True)
class DirtSpec:
    """What is on the table: a scribble (task "wipe") or lentils (task "sweep", positions (n_lentils, 2));
    for a sweep, `binned` (n_binned, 2) the lentils already in the bin (seen, not dirt)."""

    task: str
    scribble: Scribble | None = None
    lentils: np.ndarray | None = None
    meta: dict = field(default_factory=dict)
    binned: np.ndarray | None = None

    def points(self) -> np.ndarray:
        """Every dirt point (n, 2): stroke vertices or lentil centres."""
        if self.task == "wipe":
            return np.concatenate(self.scribble.strokes, axis=0)
        return self.lentils

    def to_dict(self) -> dict:
        out: dict = {"task": self.task}
        if self.scribble is not None:
            out["scribble"] = {"strokes": [np.round(s, 6).tolist() for s in self.scribble.strokes],
                               "width": float(self.scribble.width)}
            if self.scribble.amount != 1.0:
                out["scribble"]["amount"] = float(self.scribble.amount)
        if self.lentils is not None:
            out["lentils"] = np.round(self.lentils, 6).tolist()
        if self.binned is not None and len(self.binned):
            out["binned"] = np.round(self.binned, 6).tolist()
        if self.meta:
            out["meta"] = self.meta
        return out


def _points(value, where: str) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise DirtSpecError(f"{where}: expected a list of [x, y] points in metres, got {str(value)[:60]}") from None
    if array.ndim != 2 or array.shape[1] != 2:
        raise DirtSpecError(f"{where}: expected a list of [x, y] points (shape (n, 2)), got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise DirtSpecError(f"{where}: points must be finite numbers")
    return array


def _check_apart(points: np.ndarray, where: str) -> None:
    """Lentils are bodies: two whose discs overlap would start the simulation deep in contact."""
    if len(points) < 2:
        return
    d = np.linalg.norm(points[:, None, :] - points[None, :, :], axis=2)
    d[np.diag_indices(len(points))] = np.inf
    i, j = np.unravel_index(np.argmin(d), d.shape)
    if d[i, j] < LENTIL_DIAMETER - 1e-9:
        i, j = sorted((int(i), int(j)))
        raise DirtSpecError(f"{where}[{i}] and {where}[{j}] are {d[i, j] * 1e3:.1f} mm apart; lentils are "
                            f"{LENTIL_DIAMETER * 1e3:.0f} mm discs, so their centres must be at least that far apart")


def dirt_from_dict(data, workspace: Workspace = WORKSPACE) -> DirtSpec:
    """Validate and build a DirtSpec; errors name the key and what was expected."""
    if not isinstance(data, dict):
        raise DirtSpecError(f"a dirt spec must be a JSON object, got {type(data).__name__}")
    task = data.get("task")
    if task not in TASKS:
        raise DirtSpecError(f"task: expected one of {list(TASKS)}, got {task!r}")
    allowed = {"task", "meta"} | ({"scribble"} if task == "wipe" else {"lentils", "binned"})
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise DirtSpecError(f"unknown key {unknown[0]!r} for task {task!r}; expected {sorted(allowed)}")
    meta = data.get("meta", {})
    if not isinstance(meta, dict):
        raise DirtSpecError(f"meta: expected an object, got {type(meta).__name__}")
    if task == "wipe":
        scribble = data.get("scribble")
        if not isinstance(scribble, dict) or "strokes" not in scribble:
            raise DirtSpecError('scribble: expected {"strokes": [[[x, y], ...], ...], "width": w}')
        extra = sorted(set(scribble) - {"strokes", "width", "amount"})
        if extra:
            raise DirtSpecError(f"unknown key scribble.{extra[0]!r}; expected 'strokes', 'width' and 'amount'")
        strokes_in = scribble["strokes"]
        if not isinstance(strokes_in, list) or not strokes_in:
            raise DirtSpecError("scribble.strokes: expected at least one stroke, got none")
        strokes = tuple(_points(s, f"scribble.strokes[{i}]") for i, s in enumerate(strokes_in))
        for i, s in enumerate(strokes):
            if len(s) < 2:
                raise DirtSpecError(f"scribble.strokes[{i}]: a stroke needs at least 2 points, got {len(s)}")
        width = scribble.get("width", 0.006)
        if isinstance(width, bool) or not isinstance(width, (int, float)) or not 0.001 <= width <= 0.03:
            raise DirtSpecError(f"scribble.width: expected a pen width between 0.001 and 0.03 m, got {width!r}")
        n_points = sum(len(s) for s in strokes)
        if n_points > MAX_STROKE_POINTS:
            raise DirtSpecError(f"scribble.strokes: {n_points} points; expected at most {MAX_STROKE_POINTS} over all strokes")
        amount = scribble.get("amount", 1.0)
        if isinstance(amount, bool) or not isinstance(amount, (int, float)) or not MIN_INK_AMOUNT <= amount <= 1.0:
            raise DirtSpecError(f"scribble.amount: expected the ink left as a fraction in [{MIN_INK_AMOUNT}, 1] "
                                f"(a pen line is 1; fainter is a clean table), got {amount!r}")
        spec = DirtSpec("wipe", scribble=Scribble(strokes, float(width), float(amount)), meta=meta)
    else:
        if "lentils" not in data:
            raise DirtSpecError("lentils: expected a list of [x, y] lentil centres, got no 'lentils' key")
        lentils = _points(data["lentils"], "lentils") if data["lentils"] else np.zeros((0, 2))
        if len(lentils) == 0:
            raise DirtSpecError("lentils: expected at least one lentil, got none")
        binned = _points(data["binned"], "binned") if data.get("binned") else None
        total = len(lentils) + (0 if binned is None else len(binned))
        if total > MAX_LENTILS:
            raise DirtSpecError(f"lentils: {total} lentils (binned included); expected at most {MAX_LENTILS}: each is a "
                                f"body of the simulation, which slows with their number")
        _check_apart(lentils, "lentils")
        if binned is not None:
            _check_apart(binned, "binned")
        spec = DirtSpec("sweep", lentils=lentils, meta=meta, binned=binned)
        if meta.get("partly_cleaned") is True:
            workspace = Workspace((workspace.x[0], max(workspace.x[1], PUSHED_X_MAX)),
                                  (workspace.y[0], max(workspace.y[1], PUSHED_Y_MAX)))
    check_in_workspace(spec, workspace)
    return spec


def check_in_workspace(spec: DirtSpec, workspace: Workspace = WORKSPACE) -> None:
    """Raise DirtSpecError naming the first dirt point outside `workspace`."""
    points = spec.points()
    inside = workspace.contains(points)
    if not inside.all():
        i = int(np.argmin(inside))
        bad = points[i]
        if spec.task == "wipe":
            ends = np.cumsum([len(stroke) for stroke in spec.scribble.strokes])
            stroke = int(np.searchsorted(ends, i, side="right"))
            where = f"scribble.strokes[{stroke}][{i - (ends[stroke - 1] if stroke else 0)}]"
        else:
            where = f"lentils[{i}]"
        raise DirtSpecError(
            f"{where}: dirt point ({bad[0]:.3f}, {bad[1]:.3f}) m is outside the workspace the robot can clean, "
            f"x in [{workspace.x[0]}, {workspace.x[1]}], y in [{workspace.y[0]}, {workspace.y[1]}] (root frame)"
        )


def load_dirt_spec(path: str | Path, workspace: Workspace = WORKSPACE) -> DirtSpec:
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise DirtSpecError(f"dirt spec {path} not found") from None
    except IsADirectoryError:
        raise DirtSpecError(f"dirt spec {path} is a directory; expected a JSON file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DirtSpecError(f"dirt spec {path} cannot be read: {exc}") from None
    except json.JSONDecodeError as exc:
        raise DirtSpecError(f"{path}: not valid JSON ({exc})") from None
    except RecursionError:
        raise DirtSpecError(f"{path}: nested too deeply to be a dirt spec") from None
    try:
        return dirt_from_dict(data, workspace)
    except DirtSpecError as exc:
        raise DirtSpecError(f"{path.name}: {exc}") from None


def save_dirt_spec(spec: DirtSpec, path: str | Path) -> Path:
    """Write `spec` as JSON, atomically."""
    from icub_drake.io import write_atomic

    return write_atomic(path, json.dumps(spec.to_dict(), indent=None, separators=(",", ":")) + "\n")

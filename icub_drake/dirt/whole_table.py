"""Dirt anywhere across the table that two arms clean: where it lies, drawn from a seed, split between the arms.

The right arm's workspace is `spec.WORKSPACE` (x in [−0.27, −0.19], y in [0.03, 0.25]); the left arm's is
its mirror image; between them, the middle strip |y| < 0.03 is reached by either arm, each on its own
side. `WHOLE_TABLE` spans all three: 8 × 50 cm, 2.3 times the right arm's strip. Each arm cleans the dirt
on its own side of y = 0 (`split`): a stroke that crosses the middle is cut there, a lentil goes to the
side it lies on.

`sample_whole_table` draws a table of one task in one of the `PLACEMENTS`: all of it in front of one hand
(right or left), across the middle, or one patch in front of each hand (both), with the shares of
`PLACEMENT_SHARES` (both sides on a third of the tables). `sample_arm_table` draws one whose given arm's
half holds dirt (a demonstration of that arm); `arm_half` is that half in the arm's own frame. Pure numpy.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from icub_drake.dirt.sampling import sample_dirt
from icub_drake.dirt.spec import WORKSPACE, DirtSpec, Scribble, Workspace
from icub_drake.learning.mirror import mirror_points

WHOLE_TABLE = Workspace(x=WORKSPACE.x, y=(-WORKSPACE.y[1], WORKSPACE.y[1]))
# Where each placement draws its dirt: the right arm's workspace, its mirror, and a strip of the same size
# centred on the middle.
SIDE_WORKSPACES = {
    "right": WORKSPACE,
    "left": Workspace(x=WORKSPACE.x, y=(-WORKSPACE.y[1], -WORKSPACE.y[0])),
    "middle": Workspace(x=WORKSPACE.x, y=(-(WORKSPACE.y[1] - WORKSPACE.y[0]) / 2, (WORKSPACE.y[1] - WORKSPACE.y[0]) / 2)),
}
PLACEMENT_SHARES = {"right": 1 / 6, "left": 1 / 6, "middle": 1 / 3, "both": 1 / 3}
PLACEMENTS = tuple(PLACEMENT_SHARES)
SIDES = ("right", "left")
# A table holds at most as many lentils as one arm's (the samplers' 60, `eye_view.LENTIL_POOL`): each of
# the two patches of a "both" table keeps at most half of them, a random subset of its layout.
MAX_LENTILS = 60


def sample_whole_table(rng: np.random.Generator, task: str, placement: str | None = None) -> DirtSpec:
    """A table of `task` dirt in `placement` (drawn with `PLACEMENT_SHARES` when None), inside `WHOLE_TABLE`;
    ``meta["placement"]`` names it. "both" is one patch drawn in each arm's workspace, the same task."""
    if placement is None:
        placement = PLACEMENTS[int(rng.choice(len(PLACEMENTS), p=list(PLACEMENT_SHARES.values())))]
    if placement not in PLACEMENT_SHARES:
        raise ValueError(f"placement = {placement!r}; expected one of {list(PLACEMENTS)}")
    if placement != "both":
        spec = sample_dirt(rng, task, SIDE_WORKSPACES[placement])
        return dataclasses.replace(spec, meta={**spec.meta, "placement": placement})
    patches = [sample_dirt(rng, task, SIDE_WORKSPACES[side]) for side in SIDES]
    if task == "sweep":
        half = MAX_LENTILS // 2
        patches = [dataclasses.replace(p, lentils=p.lentils[np.sort(rng.permutation(len(p.lentils))[:half])]) for p in patches]
    return dataclasses.replace(merge(patches), meta={"placement": "both", "layouts": [p.meta.get("layout") for p in patches]})


def arm_placements(side: str) -> dict[str, float]:
    """The placements that put dirt on arm `side`'s half (its own side, the middle, both) with their shares
    of `PLACEMENT_SHARES`, renormalised to sum to 1."""
    _check_side(side)
    shares = {p: w for p, w in PLACEMENT_SHARES.items() if p in (side, "middle", "both")}
    total = sum(shares.values())
    return {p: w / total for p, w in shares.items()}


def sample_arm_table(rng: np.random.Generator, task: str, side: str, max_draws: int = 100) -> DirtSpec:
    """A whole table of `task` (root frame, as `sample_whole_table`) whose arm-`side` half holds dirt: the
    placement drawn from `arm_placements(side)`, the table drawn again in that placement while all its
    dirt lies on the other half (a middle table may fall wholly on one side), so that the placements keep
    their shares."""
    shares = arm_placements(side)
    placement = list(shares)[int(rng.choice(len(shares), p=list(shares.values())))]
    for _ in range(max_draws):
        spec = sample_whole_table(rng, task, placement)
        if split(spec)[side] is not None:
            return spec
    raise ValueError(f"no {placement} {task} table with dirt on the {side} half in {max_draws} draws")


def arm_half(spec: DirtSpec, side: str) -> DirtSpec | None:
    """Arm `side`'s half of the whole table `spec` (`split`) in that arm's frame: the right's as it is, the
    left's mirrored through y = 0 (as the right arm would see it); None when that half is clean. A map
    that is its own inverse: `to_root` carries such a half back."""
    half = split(spec)[_check_side(side)]
    return None if half is None else to_root(half, side)


def to_root(spec: DirtSpec, side: str) -> DirtSpec:
    """Dirt in arm `side`'s frame -> the root frame (mirrored for the left; the same map the other way)."""
    return mirror_spec(spec) if _check_side(side) == "left" else spec


def _check_side(side: str) -> str:
    if side not in SIDES:
        raise ValueError(f"side = {side!r}; expected one of {list(SIDES)}")
    return side


def merge(specs: list[DirtSpec]) -> DirtSpec:
    """One spec holding the dirt of `specs` (all of one task): their strokes or their lentils. A spec holds
    one pen, so the merged strokes take the widest of the specs' widths and a full line's ink (the
    sampler's patches are fresh lines)."""
    tasks = {s.task for s in specs}
    if len(tasks) != 1:
        raise ValueError(f"cannot merge specs of tasks {sorted(tasks)}; expected one task")
    (task,) = tasks
    if task == "wipe":
        strokes = tuple(stroke for s in specs for stroke in s.scribble.strokes)
        return DirtSpec("wipe", scribble=Scribble(strokes, max(s.scribble.width for s in specs)))
    return DirtSpec("sweep", lentils=np.concatenate([s.lentils for s in specs], axis=0))


def split(spec: DirtSpec) -> dict[str, DirtSpec | None]:
    """{"right": the dirt at y ≥ 0, "left": the dirt at y < 0} (None for a clean side). Strokes are cut
    where they cross y = 0, at the crossing point, so that no ink is lost or counted twice."""
    out: dict[str, DirtSpec | None] = {}
    for side, sign in (("right", 1.0), ("left", -1.0)):
        if spec.task == "wipe":
            pieces = tuple(p for stroke in spec.scribble.strokes for p in _pieces(stroke, sign))
            out[side] = DirtSpec("wipe", scribble=dataclasses.replace(spec.scribble, strokes=pieces)) if pieces else None
        else:
            keep = spec.lentils[:, 1] >= 0 if sign > 0 else spec.lentils[:, 1] < 0
            binned = spec.binned
            out[side] = DirtSpec("sweep", lentils=spec.lentils[keep], binned=binned) if keep.any() else None
    return out


def _pieces(stroke: np.ndarray, sign: float) -> list[np.ndarray]:
    """The runs of polyline `stroke` (n, 2) on the side sign·y ≥ 0, each cut at y = 0 (single points dropped)."""
    inside = sign * stroke[:, 1] >= 0
    pieces, current = [], []
    for i, p in enumerate(stroke):
        if i and inside[i] != inside[i - 1]:
            a, b = stroke[i - 1], p
            crossing = a + (b - a) * (a[1] / (a[1] - b[1]))
            current.append(crossing)
            if not inside[i]:
                pieces.append(np.array(current))
                current = []
        if inside[i]:
            current.append(p)
    if current:
        pieces.append(np.array(current))
    return [piece for piece in pieces if len(piece) >= 2]


def mirror_spec(spec: DirtSpec) -> DirtSpec:
    """The dirt mirrored through y = 0: what the right arm would see of the left arm's side."""
    scribble = None if spec.scribble is None else dataclasses.replace(
        spec.scribble, strokes=tuple(mirror_points(stroke) for stroke in spec.scribble.strokes))
    lentils = None if spec.lentils is None else mirror_points(spec.lentils)
    binned = None if spec.binned is None else mirror_points(spec.binned)
    return dataclasses.replace(spec, scribble=scribble, lentils=lentils, binned=binned)

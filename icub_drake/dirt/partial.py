"""Partly cleaned tables: the dirt as a pass that did not get all of it leaves it (pure numpy).

The robot looks at the table again before passes 2 and 3, so the estimator must read a half-wiped
scribble or a thinned-out pile of lentils as well as a fresh one. The first data set held fresh dirt only,
and the CNN trained on it called a half-wiped scribble "sweep" (README, episode campaigns). This module
makes such tables for the data set: one to three bands the size of a sponge's path are cleared across
the dirt, and what is left of a scribble is faded by the passages that did not quite clear it — down to
the faint traces a pass leaves (0.4 of the ink after one passage of the pressure-gated rule, 0.16 after
two). With fading only to 35 % and one band, the network trained on them still called a scribble faded
to 15 % "sweep" in 6 of 6 probes, so late passes ran the sweeping model.

Lentils are not cleared in place: a pass sweeps a lane (a sponge's width in y) to the table's edge and
then slides 3–5 cm along it towards +y (the teacher, `demonstrations.teacher`); some of its lentils fall
in the bin, the rest lie where such a pass leaves them. Measured on the first pass of seeds 0–11 with
the teacher's frames and the slide trial's TP-GMMs (commit 2044bb2; `experiments/sweeping/sweep_leftovers.py
--tpgmm`): of 222 lentils left on the table, 108 lay in a
pile along the edge (x −0.19…−0.151: the sponge's reach ends a centimetre short of it) 1.5–4.6 cm past
the slide's end in +y (10th–90th percentile, median 3.3 cm), carried there by the turned sponge's long
edge; the others stayed part-way along the lane, most where the sponge rode on a thick pile. With
lentils simply taken out of bands, the CNN read the pile along the edge as a scribble and wiped in 7 of
19 sweep episodes; trained on piles where a pass without the slide leaves them, it misread the tables a
sliding pass leaves in 5 of 8. The teacher now strokes diagonally to where the arm reaches past the
edge instead; what its passes leave (the lentils it landed on, strays beside the swath, a pile slid off
the sponge's right end) is a subset of these kinds of leftovers, so the figures stay those of the
sliding teacher.
"""

from __future__ import annotations

import numpy as np

from icub_drake.dirt.sampling import has_room
from icub_drake.dirt.spec import PUSHED_X_MAX, PUSHED_Y_MAX, WORKSPACE, DirtSpec, Scribble, Workspace

BAND_LENGTH = (0.03, 0.15)  # m, along the dirt's main direction
BAND_WIDTH = (0.04, 0.10)  # m, across it: from the sponge's short side to most of its long side
BANDS = (1, 3)  # cleared bands, inclusive
AMOUNT = (0.12, 1.0)  # ink left where the bands missed, drawn log-uniformly (faint traces as often as halves)
MIN_LEFT = 0.05  # of the points: bands that clear more than this leave too little to be a task
# A sweep pass over a lane: the share of its lentils that reach the bin; of the rest, the share left
# part-way along the lane (drawn per pass: a pass that rides on the lentils leaves most of them), the
# others lie in the pile at the edge beyond the slide's end (see the module docstring for the figures).
SWEEP_LANE_WIDTH = (0.06, 0.13)  # m: the sponge's 13 cm side, turned up to ~60°
SWEEP_BINNED = (0.2, 0.9)
SWEEP_LEFT_BEHIND = (0.0, 0.7)
LEFT_BEHIND_DY = (0.01, 0.01)  # m, mean and sd of the sideways push of a lentil left part-way
SWEEP_SLIDE = (0.03, 0.05)  # m: the sliding teacher's slide along the edge
SLIDE_END_Y_MAX = 0.265  # m: where the reachable region stopped that slide at the edge
PILE_X = (-0.185, PUSHED_X_MAX)
PILE_DY = (0.035, 0.01)  # m, mean and sd of a piled lentil's y past the slide's end
# In this share of passes the slide carries nothing (the lane ends at the reach's border, or the lentils
# slip past the sponge's end) and the pile lies at the lane's end, drifted as by the turned sponge alone:
# without such piles the network called piles along the edge away from +y "wipe" in 27 of 60 probes.
UNCARRIED = 0.5
UNCARRIED_DY = (0.012, 0.012)
# In this share of partly swept tables only a few of the lentils the passes left stay (a random few): the
# tables a good pass leaves. v4 had none with fewer than 3 lentils; its network read 3 lentils in a pile
# along the edge as a scribble in 6 of 12 probes, and in the sweep campaign it wiped in a later pass of 26
# of 48 episodes, 19 of them with 85 % or more in the bin after pass 2: 1–8 lentils left, most in the pile
# at the edge past the slide's end (seeds 11, 14: 3 and 2 lentils there, read "wipe").
THINNED = 0.4
THINNED_LEFT = (1, 8)  # lentils, inclusive
# The lentils a pass takes off the table lie in the bin, and the eye sees part of its bottom below the
# table's edge; the data set's images show an empty bin. Tried and not kept: the partly swept
# tables' lost lentils drawn in the bin (`bin_positions`): the network trained on it read the real looks of
# 8 sweep episodes exactly as v5's did (15 of 24 right, `benchmarks/estimator_looks.py`), and the probes
# with 15 lentils in the bin as without (`estimator_edge_piles.py --binned 15`: 88 and 90 of 96). Also
# tried: half the sweep tables partly swept and 1–2 lentils on half the thinned ones: test task accuracy
# 97.7 % (partly wiped tables read "sweep"), 19 of 30 real looks right (v5's network 21).
BIN_INSIDE = Workspace(x=(-0.1475, -0.0925), y=(-0.0475, 0.4075))  # m: the default bin's inside less a lentil's half-width (tested)
BIN_DY = (0.01, 0.04)  # m, mean and sd of a binned lentil's y past the y it left the table at


def _band_mask(points: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """(n,) bool: points (n, 2) inside a random band centred on one of them, along their main direction ±20°."""
    m = points.mean(axis=0)
    _, vecs = np.linalg.eigh(np.cov((points - m).T) + 1e-12 * np.eye(2))
    angle = np.arctan2(vecs[1, 1], vecs[0, 1]) + rng.uniform(-np.pi / 9, np.pi / 9)
    u = np.array([np.cos(angle), np.sin(angle)])
    w = np.array([-u[1], u[0]])
    d = points - points[rng.integers(len(points))]
    return (np.abs(d @ u) <= 0.5 * rng.uniform(*BAND_LENGTH)) & (np.abs(d @ w) <= 0.5 * rng.uniform(*BAND_WIDTH))


def _runs(stroke: np.ndarray, keep: np.ndarray) -> list[np.ndarray]:
    """The pieces of a polyline (n, 2) made of consecutive kept vertices, at least 2 each."""
    edges = np.flatnonzero(np.diff(np.r_[0, keep.astype(np.int8), 0]))
    return [stroke[a:b] for a, b in zip(edges[::2], edges[1::2]) if b - a >= 2]


def partly_cleaned(spec: DirtSpec, rng: np.random.Generator, attempts: int = 5) -> DirtSpec:
    """A scribble `spec` with 1–3 sponge-sized bands cleared across it and its remaining ink faded; a
    lentils `spec` as `partly_swept` leaves it.

    Keeps at least MIN_LEFT of the stroke points (and a 2-point stroke); a band that would clear too much
    is drawn again, up to `attempts` times, then skipped."""
    if spec.task == "sweep":
        return partly_swept(spec, rng)
    points = spec.points()
    keep = np.ones(len(points), bool)
    for _ in range(int(rng.integers(BANDS[0], BANDS[1] + 1))):
        for _ in range(attempts):
            trial = keep & ~_band_mask(points, rng)
            if trial.mean() >= MIN_LEFT and trial.sum() >= 3:
                keep = trial
                break
    pieces, start = [], 0
    for stroke in spec.scribble.strokes:
        pieces += _runs(stroke, keep[start:start + len(stroke)])
        start += len(stroke)
    if not pieces:
        pieces = list(spec.scribble.strokes)
    amount = float(np.exp(rng.uniform(*np.log(AMOUNT)))) * spec.scribble.amount
    return DirtSpec("wipe", scribble=Scribble(tuple(pieces), spec.scribble.width, amount),
                    meta=dict(spec.meta, partly_cleaned=True))


def partly_swept(spec: DirtSpec, rng: np.random.Generator) -> DirtSpec:
    """Lentils `spec` after 1–3 sweep passes, each along a lane centred on one of the lentils left.

    In a lane, SWEEP_BINNED of the lentils go in the bin; of the others SWEEP_LEFT_BEHIND stay part-way
    to the edge and the rest join the pile along it past the slide's end. Lentils never overlap (a lentil
    with no room left is counted in the bin); at least 3 and MIN_LEFT of them stay on the table after each
    pass. On THINNED of the tables only THINNED_LEFT (1–8) of them stay, drawn at random. Returns a spec
    marked partly cleaned, whose lentils may lie up to PUSHED_X_MAX and PUSHED_Y_MAX."""
    lentils = np.asarray(spec.lentils, float)
    keep_at_least = max(3, int(np.ceil(MIN_LEFT * len(lentils))))
    for _ in range(int(rng.integers(BANDS[0], BANDS[1] + 1))):
        y_lane = lentils[rng.integers(len(lentils)), 1]
        in_lane = np.abs(lentils[:, 1] - y_lane) <= 0.5 * rng.uniform(*SWEEP_LANE_WIDTH)
        binned = in_lane & (rng.random(len(lentils)) < rng.uniform(*SWEEP_BINNED))
        if len(lentils) - binned.sum() < keep_at_least:
            continue  # this pass would leave too little to be a task: not taken
        carried = rng.random() >= UNCARRIED
        slide_end = min(y_lane + rng.uniform(*SWEEP_SLIDE), SLIDE_END_Y_MAX)
        left_behind = rng.uniform(*SWEEP_LEFT_BEHIND)
        placed = list(lentils[~in_lane])
        for p in lentils[in_lane & ~binned]:
            for _ in range(30):
                if rng.random() < left_behind:
                    q = np.array([rng.uniform(p[0], max(p[0], 0.5 * (p[0] + PILE_X[0]))), p[1] + rng.normal(*LEFT_BEHIND_DY)])
                else:
                    y = slide_end + rng.normal(*PILE_DY) if carried else p[1] + rng.normal(*UNCARRIED_DY)
                    q = np.array([rng.uniform(*PILE_X), y])
                q[1] = np.clip(q[1], WORKSPACE.y[0], PUSHED_Y_MAX)  # x already lies between the lentil's and PILE_X's
                if has_room(placed, q):
                    placed.append(q)
                    break
        if len(placed) >= keep_at_least:
            lentils = np.array(placed)
    if rng.random() < THINNED:
        n = int(rng.integers(THINNED_LEFT[0], THINNED_LEFT[1] + 1))
        if n < len(lentils):
            lentils = lentils[np.sort(rng.choice(len(lentils), size=n, replace=False))]
    return DirtSpec("sweep", lentils=lentils, meta=dict(spec.meta, partly_cleaned=True))


def bin_positions(y_left: np.ndarray, rng: np.random.Generator, inside: Workspace = BIN_INSIDE) -> np.ndarray:
    """(m, 2) positions on the bin's bottom (`DirtSpec.binned`) of lentils that left the table at y
    `y_left` (n,): anywhere across the bin in x, BIN_DY past their y; m ≤ n, a lentil with no room left
    in 30 draws (a full bin) is left out."""
    placed: list[np.ndarray] = []
    for y in y_left:
        for _ in range(30):
            q = np.array([rng.uniform(*inside.x), np.clip(y + rng.normal(*BIN_DY), *inside.y)])
            if has_room(placed, q):
                placed.append(q)
                break
    return np.array(placed).reshape(-1, 2)

"""Partly cleaned tables: the dirt as a pass that did not get all of it leaves it (pure numpy).

The robot looks at the table again before passes 2 and 3, so the estimator must read a half-wiped
scribble or a thinned-out pile of lentils as well as a fresh one. The first data set held fresh dirt only,
and the CNN trained on it called a half-wiped scribble "sweep" (README, episode campaigns). This module
makes such tables for the data set: one to three bands the size of a sponge's path are cleared across
the dirt, and what is left of a scribble is faded by the passages that did not quite clear it — down to
the faint traces a pass leaves (0.4 of the ink after one passage of the pressure-gated rule, 0.16 after
two). With fading only to 35 % and one band, the network trained on them still called a scribble faded
to 15 % "sweep" in 6 of 6 probes, so late passes ran the sweeping model.
"""

from __future__ import annotations

import numpy as np

from icub_drake.dirt.spec import DirtSpec, Scribble

BAND_LENGTH = (0.03, 0.15)  # m, along the dirt's main direction
BAND_WIDTH = (0.04, 0.10)  # m, across it: from the sponge's short side to most of its long side
BANDS = (1, 3)  # cleared bands, inclusive
AMOUNT = (0.12, 1.0)  # ink left where the bands missed, drawn log-uniformly (faint traces as often as halves)
MIN_LEFT = 0.05  # of the points: bands that clear more than this leave too little to be a task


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
    """`spec` with 1–3 sponge-sized bands cleared across it; a scribble's remaining ink is also faded.

    Keeps at least MIN_LEFT of the points (and 3 lentils or a 2-point stroke); a band that would clear
    too much is drawn again, up to `attempts` times, then skipped (for a sweep with no band: `spec`)."""
    points = spec.points()
    keep = np.ones(len(points), bool)
    for _ in range(int(rng.integers(BANDS[0], BANDS[1] + 1))):
        for _ in range(attempts):
            trial = keep & ~_band_mask(points, rng)
            if trial.mean() >= MIN_LEFT and trial.sum() >= 3:
                keep = trial
                break
    if spec.task == "sweep":
        return DirtSpec("sweep", lentils=spec.lentils[keep], meta=dict(spec.meta, partly_cleaned=True))
    pieces, start = [], 0
    for stroke in spec.scribble.strokes:
        pieces += _runs(stroke, keep[start:start + len(stroke)])
        start += len(stroke)
    if not pieces:
        pieces = list(spec.scribble.strokes)
    amount = float(np.exp(rng.uniform(*np.log(AMOUNT)))) * spec.scribble.amount
    return DirtSpec("wipe", scribble=Scribble(tuple(pieces), spec.scribble.width, amount),
                    meta=dict(spec.meta, partly_cleaned=True))

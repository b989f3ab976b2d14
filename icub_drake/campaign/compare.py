"""Two campaigns on the seeds both completed: per task and condition, the median cleaned fraction after
each pass, and the difference after pass 3 with a paired bootstrap interval.

A sweep episode's outcome is partly chance (a nanometre's nudge of the lentils moves it by points), so a
difference whose interval holds 0 is not one the campaigns show; pairing by seed removes the tables'
own spread from the interval.
"""

from __future__ import annotations

import statistics
from pathlib import Path

import numpy as np

from icub_drake.campaign.results import read_episodes

PASSES = ("pass1", "pass2", "pass3")


def complete_rows(folder: str | Path) -> dict[tuple[str, str, int], dict]:
    """{(task, condition, seed): row} of the complete episodes in folder/episodes.csv (any pass count; the
    comparison reads passes 1–3)."""
    path = Path(folder) / "episodes.csv"
    if not path.is_file():
        raise FileNotFoundError(f"{path}: not found; expected a campaign folder written by `icub-drake evaluate`")
    rows = read_episodes(path, None)
    return {(r["task"], r["condition"], r["seed"]): r for r in rows if r["status"] == "complete"}


def median_difference(a, b, resamples: int = 10_000, seed: int = 0) -> tuple[float, float, float]:
    """median(a) − median(b) and its 95 % paired bootstrap interval; a (n,), b (n,): a[i], b[i] the same seed."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.shape != b.shape or a.ndim != 1 or len(a) == 0:
        raise ValueError(f"expected two paired, non-empty 1-D samples, got shapes {a.shape} and {b.shape}")
    idx = np.random.default_rng(seed).integers(0, len(a), size=(resamples, len(a)))
    diffs = np.median(a[idx], axis=1) - np.median(b[idx], axis=1)
    lo, hi = np.percentile(diffs, [2.5, 97.5])
    return float(np.median(a) - np.median(b)), float(lo), float(hi)


def comparison_table(a_folder: str | Path, b_folder: str | Path, pair: tuple[str, str] | None = None) -> str:
    """Markdown: each condition of A against the same condition of B, or with `pair` (CA, CB) condition CA
    of A against CB of B (A and B may be one folder), on the seeds both completed."""
    a, b = complete_rows(a_folder), complete_rows(b_folder)
    if pair:
        ca, cb = pair
        pairs = sorted({(k[0], ca, cb) for k in a if k[1] == ca} & {(k[0], ca, cb) for k in b if k[1] == cb})
    else:
        pairs = sorted((t, c, c) for t, c in {k[:2] for k in a} & {k[:2] for k in b})
    lines = [f"| task | condition | seeds in both | median after pass 1 / 2 / 3: {Path(a_folder).name} | "
             f"{Path(b_folder).name} | pass 3, difference (95 % CI) |", "|---|---|---|---|---|---|"]
    for task, ca, cb in pairs:
        seeds = sorted(k[2] for k in a if k[:2] == (task, ca) and (task, cb, k[2]) in b)
        if not seeds:
            continue

        def medians(rows, condition):
            return " / ".join(f"{statistics.median(rows[(task, condition, s)][p] for s in seeds):.1%}" for p in PASSES)

        d, lo, hi = median_difference([a[(task, ca, s)]["pass3"] for s in seeds], [b[(task, cb, s)]["pass3"] for s in seeds])
        condition = ca if ca == cb else f"{ca} / {cb}"
        lines.append(f"| {task} | {condition} | {len(seeds)} ({seeds[0]}–{seeds[-1]}) | {medians(a, ca)} | "
                     f"{medians(b, cb)} | {100 * d:+.1f} points ({100 * lo:+.1f} to {100 * hi:+.1f}) |")
    if len(lines) == 2:
        raise ValueError(f"{a_folder} and {b_folder} have no complete episodes of the same task, condition and seed")
    return "\n".join(lines)

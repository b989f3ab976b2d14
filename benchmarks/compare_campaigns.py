"""Two campaign folders on the seeds both completed: per task and condition, the median cleaned fraction
after each pass (the figures the README and BENCHMARKS.md give for "the same seeds").

    .venv/bin/python benchmarks/compare_campaigns.py benchmarks/campaigns/sweep_foam benchmarks/campaigns/sweep_foam_blind
    .venv/bin/python benchmarks/compare_campaigns.py A A --pair cnn,truth   # two conditions of one campaign

Reads only the folders' episodes.csv, with the campaign's own reader (`icub_drake.campaign.results`:
header and rows checked); prints a Markdown table. The last column is the difference of the two medians
after pass 3 with a 95 % bootstrap interval, seeds resampled in pairs (10 000 resamples, seeded): a sweep
episode's outcome is partly chance (README, "One sweep episode is one draw"), so a difference whose
interval holds 0 is not one the campaigns show.
"""

import argparse
import statistics
from pathlib import Path

import numpy as np

from icub_drake.campaign.results import ResultsError, columns, read_episodes

PASSES = ("pass1", "pass2", "pass3")


def complete_rows(folder: Path) -> dict:
    """{(task, condition, seed): row} of the complete episodes of a 3-pass campaign in folder/episodes.csv."""
    path = folder / "episodes.csv"
    if not path.is_file():
        raise SystemExit(f"{path}: not found; expected a campaign folder written by `icub-drake evaluate`")
    try:
        rows = read_episodes(path, columns(3))
    except ResultsError as exc:
        raise SystemExit(str(exc)) from None
    return {(r["task"], r["condition"], r["seed"]): r for r in rows if r["status"] == "complete"}


def median_difference(a: list[float], b: list[float], resamples: int = 10_000, seed: int = 0) -> tuple[float, float, float]:
    """median(a) − median(b) and its 95 % paired bootstrap interval (a[i], b[i]: the same seed)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    idx = np.random.default_rng(seed).integers(0, len(a), size=(resamples, len(a)))
    diffs = np.median(a[idx], axis=1) - np.median(b[idx], axis=1)
    lo, hi = np.percentile(diffs, [2.5, 97.5])
    return float(np.median(a) - np.median(b)), float(lo), float(hi)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a", type=Path)
    parser.add_argument("b", type=Path)
    parser.add_argument("--pair", help="CONDITION_A,CONDITION_B: compare these two instead of each condition with itself")
    args = parser.parse_args()
    a, b = complete_rows(args.a), complete_rows(args.b)
    if args.pair:
        ca, _, cb = args.pair.partition(",")
        if not ca or not cb:
            raise SystemExit(f"--pair: expected two conditions as A,B, got {args.pair!r}")
        pairs = sorted({(k[0], ca, cb) for k in a if k[1] == ca} & {(k[0], ca, cb) for k in b if k[1] == cb})
    else:
        pairs = sorted((t, c, c) for t, c in {k[:2] for k in a} & {k[:2] for k in b})
    print(f"| task | condition | seeds in both | median after pass 1 / 2 / 3: {args.a.name} | {args.b.name} "
          f"| pass 3, difference (95 % CI) |\n|---|---|---|---|---|---|")
    for task, ca, cb in pairs:
        seeds = sorted(k[2] for k in a if k[:2] == (task, ca) and (task, cb, k[2]) in b)
        if not seeds:
            continue

        def medians(rows, condition):
            return " / ".join(f"{statistics.median(rows[(task, condition, s)][p] for s in seeds):.1%}" for p in PASSES)

        d, lo, hi = median_difference([a[(task, ca, s)]["pass3"] for s in seeds], [b[(task, cb, s)]["pass3"] for s in seeds])
        condition = ca if ca == cb else f"{ca} / {cb}"
        print(f"| {task} | {condition} | {len(seeds)} ({seeds[0]}–{seeds[-1]}) | {medians(a, ca)} | {medians(b, cb)} "
              f"| {100 * d:+.1f} points ({100 * lo:+.1f} to {100 * hi:+.1f}) |")


if __name__ == "__main__":
    main()

"""Two campaign folders on the seeds both completed: per task and condition, the median cleaned fraction
after each pass (the figures the README and BENCHMARKS.md give for "the same seeds").

    .venv/bin/python benchmarks/compare_campaigns.py benchmarks/campaigns/sweep_v3 benchmarks/campaigns/sweep_slide_trial

Reads only the folders' episodes.csv, with the campaign's own reader (`icub_drake.campaign.results`:
header and rows checked); prints a Markdown table.
"""

import argparse
import statistics
from pathlib import Path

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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a", type=Path)
    parser.add_argument("b", type=Path)
    args = parser.parse_args()
    a, b = complete_rows(args.a), complete_rows(args.b)
    print(f"| task | condition | seeds in both | median after pass 1 / 2 / 3: {args.a.name} | {args.b.name} |\n|---|---|---|---|---|")
    for task, condition in sorted({k[:2] for k in a} & {k[:2] for k in b}):
        seeds = sorted(k[2] for k in a if k[:2] == (task, condition) and k in b)
        if not seeds:
            continue

        def medians(rows):
            return " / ".join(f"{statistics.median(rows[(task, condition, s)][p] for s in seeds):.1%}" for p in PASSES)

        print(f"| {task} | {condition} | {len(seeds)} ({seeds[0]}–{seeds[-1]}) | {medians(a)} | {medians(b)} |")


if __name__ == "__main__":
    main()

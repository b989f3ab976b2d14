"""A sweep campaign's episodes by lentil layout: which kinds of table its failures were.

    .venv/bin/python benchmarks/campaign_by_layout.py runs/campaign_sweep [--out by_layout.md]

Reads `episodes.csv` of an `icub-drake evaluate` folder, redraws each sweep seed's dirt
(`sample_dirt(default_rng(seed), "sweep")`, as the campaign did) for its layout and lentil count, and
prints per condition and layout: episodes, successes (≥ 90 % in the bin after the last pass), the median
in the bin and the seeds that failed.
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict
from pathlib import Path

import numpy as np

SUCCESS = 0.9
LAYOUTS_COMMIT = "a97b491"  # the first commit whose sampler draws layouts: earlier campaigns' seeds drew clusters


def drew_layouts(campaign: Path) -> bool:
    """Whether the campaign's seeds drew their lentils from today's layouts: its settings name them, or
    the commit it ran at descends from `LAYOUTS_COMMIT`."""
    import json
    import subprocess

    record = json.loads((campaign / "campaign.json").read_text())
    if "dirt" in record.get("settings", {}):
        return True
    commit = record.get("source", {}).get("git_commit")
    if not commit:
        return False
    ancestry = subprocess.run(["git", "merge-base", "--is-ancestor", LAYOUTS_COMMIT, commit],
                              cwd=Path(__file__).resolve().parent, capture_output=True)
    return ancestry.returncode == 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("campaign", type=Path, help="folder written by `icub-drake evaluate`")
    ap.add_argument("--out", type=Path, default=None, help="markdown file to write (default: print only)")
    args = ap.parse_args(argv)
    csv_path = args.campaign / "episodes.csv"
    if not csv_path.is_file():
        raise SystemExit(f"{csv_path}: not found; expected a campaign folder")
    if not drew_layouts(args.campaign):
        raise SystemExit(f"{args.campaign}: made before the sampler drew lentil layouts (commit {LAYOUTS_COMMIT}); "
                         "its seeds' lentils were compact clusters")
    from icub_drake.dirt.sampling import sample_dirt

    with csv_path.open(newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["task"] == "sweep"]
    if not rows:
        raise SystemExit(f"{csv_path}: no sweep episodes")
    last = max((k for k in rows[0] if k.startswith("pass") and k[4:].isdigit()), key=lambda k: int(k[4:]))
    groups: dict[tuple[str, str], list[tuple[int, float]]] = defaultdict(list)
    for r in rows:
        layout = sample_dirt(np.random.default_rng(int(r["seed"])), "sweep").meta.get("layout", "?")
        cleaned = float(r[last]) if r["status"] == "complete" and r[last] else float("nan")
        groups[(r["condition"], layout)].append((int(r["seed"]), cleaned))
    lines = [f"`.venv/bin/python benchmarks/campaign_by_layout.py {args.campaign}`: {len(rows)} sweep episodes; "
             f"success: ≥ {SUCCESS:.0%} in the bin after pass {last[4:]}, diverged or failed episodes count as failures.", "",
             "| condition | layout | episodes | successes | median in the bin | failed seeds (in the bin) |",
             "|---|---|---|---|---|---|"]
    for (condition, layout), eps in sorted(groups.items()):
        values = np.array([c for _, c in eps])
        ok = np.nan_to_num(values, nan=-1.0) >= SUCCESS
        failed = ", ".join(f"{s} ({'—' if np.isnan(c) else f'{100 * c:.0f} %'})" for (s, c), good in zip(eps, ok) if not good)
        lines.append(f"| {condition} | {layout} | {len(eps)} | {int(ok.sum())} | {100 * np.nanmedian(values):.0f} % | {failed or '—'} |")
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out is not None:
        from icub_drake.io import write_atomic

        write_atomic(args.out, text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

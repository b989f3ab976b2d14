"""A drawn-table campaign's episodes by the height of their table: are higher tables cleaned as well as
lower ones?

    .venv/bin/python benchmarks/campaign_by_height.py runs/drawn_both_arms_wt [--out by_height.md]

Reads `episodes.csv` and `campaign.json` of an `icub-drake evaluate --appearance ...` folder, redraws each
seed's scene (`appearance.episode_scene`, as the campaign did) for its table's height, and prints per task
and condition and per band of the table's lift over the default (cm): episodes, successes with their 95 %
Wilson interval, the median cleaned after the last pass and the worst tracking.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

BANDS = ("-3 to -1.5", "-1.5 to 0", "0 (the default)", "0 to +1.5", "+1.5 to +3")


def band(lift_cm: float) -> str:
    """The `BANDS` label of a table lift (cm over the default)."""
    if abs(lift_cm) < 1e-6:
        return BANDS[2]
    return BANDS[0] if lift_cm < -1.5 else BANDS[1] if lift_cm < 0 else BANDS[3] if lift_cm <= 1.5 else BANDS[4]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("campaign", type=Path, help="an icub-drake evaluate folder")
    ap.add_argument("--out", type=Path, help="also write the table here")
    args = ap.parse_args(argv)
    from icub_drake.appearance import episode_scene
    from icub_drake.campaign.results import read_episodes
    from icub_drake.campaign.summary import succeeded, wilson_interval
    from icub_drake.config import DEFAULT_TABLE_Z, load_scenario
    from icub_drake.evaluate import column_passes
    from icub_drake.io import write_atomic

    record = json.loads((args.campaign / "campaign.json").read_text())
    arguments, passes = record["arguments"], column_passes(record["settings"]["passes"])
    base = load_scenario(args.campaign / "scenario.yaml")
    rows = read_episodes(args.campaign / "episodes.csv", None)
    lines = [f"`benchmarks/campaign_by_height.py {args.campaign}` — the campaign of `{record['command']}`", "",
             "| task | condition | table lift (cm) | episodes | successes (95 % CI) | cleaned after the last pass, median | "
             "tracking RMS, max (mm) |", "|---|---|---|---|---|---|---|"]
    lift = {}
    for row in rows:
        if row["seed"] not in lift:
            scene = episode_scene(base, arguments["appearance"], row["seed"])
            lift[row["seed"]] = 100 * (scene.table.xyz[2] - DEFAULT_TABLE_Z)
    for task, condition in sorted({(r["task"], r["condition"]) for r in rows}, key=lambda g: (g[0] != "wipe", g)):
        for name in BANDS:
            group = [r for r in rows if r["task"] == task and r["condition"] == condition and band(lift[r["seed"]]) == name]
            if not group:
                continue
            wins = sum(succeeded(r, passes) for r in group)
            a, b = wilson_interval(wins, len(group))
            cleaned = [r[f"pass{passes}"] for r in group if r["status"] == "complete" and r.get(f"pass{passes}") is not None]
            tracking = [r["tracking_rms_mm"] for r in group if r.get("tracking_rms_mm") is not None]
            lines.append(f"| {task} | {condition} | {name} | {len(group)} | {wins} ({a:.0%}–{b:.0%}) | "
                         f"{np.median(cleaned):.1%} | {max(tracking, default=float('nan')):.2f} |")
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        write_atomic(args.out, text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Campaign throughput: episodes per hour of `icub-drake evaluate` with 1 and 2 workers on the same episodes.

Each worker count runs the same campaign (same tasks, seeds and conditions) into a fresh temporary folder
and is timed from start to the summary written, so process start-up, model loading and the summary
count, as in a real campaign. Writes a Markdown table (default benchmarks/campaign_results.md).

    .venv/bin/python benchmarks/bench_campaign.py [--task wipe] [--episodes 4] [--conditions truth]
        [--passes 3] [--timing default] [--workers 1,2] [--ray ADDRESS] [--out benchmarks/campaign_results.md]

A quick check that it runs: ``--episodes 2 --passes 1 --timing short --out /tmp/campaign.md``.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import shlex
import sys
import tempfile
import time

from icub_drake.evaluate import CampaignConfig, run_campaign
from icub_drake.io import write_atomic


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", choices=("wipe", "sweep", "both"), default="wipe")
    parser.add_argument("--episodes", type=int, default=4, help="episodes per task and condition")
    parser.add_argument("--conditions", default="truth")
    parser.add_argument("--passes", type=int, default=3)
    parser.add_argument("--timing", choices=("default", "short"), default="default")
    parser.add_argument("--workers", default="1,2", help="comma-separated worker counts to compare")
    parser.add_argument("--ray", metavar="ADDRESS", help="time Ray tasks instead of local processes")
    parser.add_argument("--tpgmm", help="TP-GMMs npz (default: the shipped models)")
    parser.add_argument("--out", default="benchmarks/campaign_results.md")
    args = parser.parse_args()
    base = CampaignConfig(tasks=("wipe", "sweep") if args.task == "both" else (args.task,), episodes=args.episodes,
                          conditions=tuple(args.conditions.split(",")), passes=args.passes, timing=args.timing,
                          ray=args.ray, **({"tpgmm": args.tpgmm} if args.tpgmm else {}))
    command = shlex.join([".venv/bin/python", "benchmarks/bench_campaign.py", *sys.argv[1:]])
    lines = [f"`{command}` ({datetime.date.today()}, {platform.machine()}, {os.cpu_count()} cores, Python "
             f"{platform.python_version()}; {'Ray ' + args.ray if args.ray else 'local processes'}): "
             f"{len(base.tasks) * args.episodes * len(base.conditions)} episodes of {args.passes} "
             f"{args.timing}-timing pass{'es' if args.passes != 1 else ''} per row.", "",
             "| workers | wall (s) | episodes per hour | speed-up | complete | median real-time factor |",
             "|---|---|---|---|---|---|"]
    first = None
    for workers in (int(w) for w in args.workers.split(",")):
        config = CampaignConfig(**{**base.__dict__, "workers": workers})
        with tempfile.TemporaryDirectory(prefix="bench_campaign_") as out:
            start = time.perf_counter()
            result = run_campaign(config, out, command=command, progress=False)
            wall = time.perf_counter() - start
        if result.interrupted:
            raise SystemExit("interrupted")
        per_hour = 3600 * result.ran / wall
        first = first or per_hour
        complete = sum(g["complete"] for g in result.summaries)
        rtf = [g["realtime_factor"]["median"] for g in result.summaries if g["realtime_factor"]["median"] is not None]
        lines.append(f"| {workers} | {wall:.1f} | {per_hour:.0f} | {per_hour / first:.2f}× | {complete} of "
                     f"{result.ran} | {', '.join(f'{r:.2f}' for r in rtf) or '–'} |")
        print(lines[-1], flush=True)
    text = "\n".join(lines) + "\n"
    print(text)
    write_atomic(args.out, text)


if __name__ == "__main__":
    main()

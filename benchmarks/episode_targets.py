"""The closed-loop targets over many seeded episodes: cleaned fraction per pass, forces, tracking, speed.

    .venv/bin/python benchmarks/episode_targets.py --task wipe --frames truth --seeds 0:20 --workers 2

Each seed samples its dirt (``sample_dirt(default_rng(seed), task)``) and runs 3 passes without video or
replay. Writes ``benchmarks/targets_<task>_<frames>.csv`` (one row per episode) and ``.md`` (the summary:
medians and the fraction of episodes meeting each target). The campaign tool proper is
``icub-drake evaluate`` (resumable, several conditions, Wilson intervals); this script, the measurement
behind the README's table, runs the same episode function (`icub_drake.campaign.episode.run_episode`).
"""

from __future__ import annotations

import argparse
import csv
import datetime
import io
import os
import platform

import numpy as np

from icub_drake.campaign.episode import EpisodeJob
from icub_drake.campaign.executors import LocalProcesses, run_jobs
from icub_drake.io import write_atomic
from icub_drake.simulate import DEFAULT_CHECKPOINT, DEFAULT_TPGMM


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", choices=("wipe", "sweep"), required=True)
    parser.add_argument("--frames", choices=("truth", "cnn"), default="truth")
    parser.add_argument("--seeds", default="0:20", help="START:STOP")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    start, stop = (int(v) for v in args.seeds.split(":"))
    checkpoint = str(DEFAULT_CHECKPOINT) if args.frames == "cnn" else None
    jobs = [EpisodeJob(args.task, args.frames, s, 3, str(DEFAULT_TPGMM), checkpoint=checkpoint)
            for s in range(start, stop)]
    # The campaign tool's episode function and executor (`icub-drake evaluate` is the full tool): one
    # spawned process per episode, so a worker that dies costs its episode, not the campaign.
    rows = []
    run_jobs(jobs, LocalProcesses(args.workers), lambda job, row: rows.append(row))
    rows.sort(key=lambda r: r["seed"])
    stem = f"benchmarks/targets_{args.task}_{args.frames}"
    fields = sorted({k for r in rows for k in r}, key=lambda k: (k != "seed", k))
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=fields)
    writer.writeheader()
    writer.writerows(rows)
    write_atomic(stem + ".csv", buf.getvalue())
    ok = [r for r in rows if r["status"] == "complete"]
    col = lambda k: np.array([r[k] for r in ok], float)  # noqa: E731
    final_target, first_target = (0.95, 0.70) if args.task == "wipe" else (0.90, None)
    lines = [f"`.venv/bin/python benchmarks/episode_targets.py --task {args.task} --frames {args.frames} --seeds {args.seeds}` "
             f"({datetime.date.today()}, {platform.machine()}, {os.cpu_count()} cores, {args.workers} workers): "
             f"{len(ok)} of {len(rows)} episodes ran" + (f"; failed or diverged seeds: {[r['seed'] for r in rows if r['status'] != 'complete']}" if len(ok) < len(rows) else "") + ".",
             "", "| figure | median | min | max | target | episodes meeting it |", "|---|---|---|---|---|---|"]

    def row(name, values, target, better):
        meets = "" if target is None else f"{np.mean(better(values, target)):.0%}"
        lines.append(f"| {name} | {np.median(values):.3g} | {values.min():.3g} | {values.max():.3g} | "
                     f"{'' if target is None else target} | {meets} |")

    if ok:
        row("cleaned after pass 1", col("pass1"), first_target, np.greater_equal)
        row("cleaned after pass 2", col("pass2"), None, None)
        row("cleaned after pass 3", col("pass3"), final_target, np.greater_equal)
        if args.task == "sweep":
            row("lentils off the table elsewhere", col("off_table"), 0.05, np.less_equal)
        row("peak contact force (N)", col("max_force_N"), 20, np.less_equal)
        row("tracking RMS in contact, worst pass (mm)", col("tracking_rms_mm"), 5, np.less_equal)
        row("arm–table contact samples", col("arm_table_contacts"), 0, np.less_equal)
        row("real-time factor (2 episodes at once)", col("realtime_factor"), None, None)
    text = "\n".join(lines) + "\n"
    print(text)
    write_atomic(stem + ".md", text)


if __name__ == "__main__":
    main()

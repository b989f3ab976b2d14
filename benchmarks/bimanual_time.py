"""Both arms at once against one after the other: how long the arms are busy on tables dirty on both sides.

For `--tables` both-sided tables (`sample_whole_table(..., "both")`, seeds from `--seed`), the both-arm
episode runs twice with the teacher's frames: as the product runs it (the arms clean at once where their
paths keep `ARMS_CLEARANCE` apart) and with the arms always in turns (clearance infinite: the left arm
waits until the right one is home). A pass's period is fixed, so what the schedule changes is each
pass's busy time, from its look until the last arm is home again (`busy_s` in metrics.json); an episode's
is the sum over its passes. Also the cleaned fraction of both runs, and each run's real-time factor.

    .venv/bin/python benchmarks/bimanual_time.py [--task wipe] [--tables 6] [--passes 3] [--seed 8000] [--out benchmarks/bimanual_time.md]
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import time
from pathlib import Path

import numpy as np

from icub_drake.config import load_scenario
from icub_drake.dirt.whole_table import sample_whole_table
from icub_drake.episode import build_episode, run_pass, watch_for_divergence
from icub_drake.estimators import make_estimator
from icub_drake.io import write_atomic
from icub_drake.simulate import load_models
from icub_drake.systems.tp_gmr_trajectory_source import ARMS_CLEARANCE
from icub_drake.tasks import CLEANED_KEY

MODES = {"at once": ARMS_CLEARANCE, "in turns": math.inf}


def run(scenario, spec, seed: int, passes: int, clearance: float, models) -> dict:
    from pydrake.systems.analysis import Simulator

    estimators, uses_dirt = make_estimator("truth", spec.task, scenario, seed)
    episode = build_episode(scenario, spec, estimators, models, uses_dirt=uses_dirt, arms_clearance=clearance)
    simulator = Simulator(episode.diagram, episode.context)
    watch_for_divergence(episode, simulator)
    simulator.Initialize()
    start = time.perf_counter()
    records = [run_pass(episode, simulator, k) for k in range(passes)]
    wall = time.perf_counter() - start
    return {"busy_s": sum(r["busy_s"] for r in records), "cleaned": records[-1][CLEANED_KEY[spec.task]],
            "rtf": simulator.get_context().get_time() / wall, "arm_contacts": sum(r["arm_contacts"] for r in records)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--task", choices=("wipe", "sweep"), default="wipe")
    parser.add_argument("--tables", type=int, default=6)
    parser.add_argument("--passes", type=int, default=3)
    parser.add_argument("--seed", type=int, default=8000)
    parser.add_argument("--out", type=Path, default=Path("benchmarks/bimanual_time.md"))
    args = parser.parse_args(argv)
    scenario, models = load_scenario("both_arms"), load_models()
    start = time.time()
    rows = []
    for seed in range(args.seed, args.seed + args.tables):
        spec = sample_whole_table(np.random.default_rng(seed), args.task, "both")
        rows.append((seed, {mode: run(scenario, spec, seed, args.passes, c, models) for mode, c in MODES.items()}))
    ratios = np.array([r["at once"]["busy_s"] / r["in turns"]["busy_s"] for _, r in rows])
    lines = [
        "# Both arms at once against one after the other",
        "",
        f"`.venv/bin/python benchmarks/bimanual_time.py --task {args.task} --tables {args.tables} --passes {args.passes} "
        f"--seed {args.seed}` ({platform.machine()}, {os.cpu_count()} cores; {time.time() - start:.0f} s; the real-time "
        "factors depend on what else ran). Busy time: from each pass's look until the last arm is home, summed "
        "over the passes.",
        "",
        "| seed | busy at once (s) | busy in turns (s) | ratio | cleaned at once | cleaned in turns | arm contacts | real-time factor at once |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for (seed, r), ratio in zip(rows, ratios):
        a, t = r["at once"], r["in turns"]
        lines.append(f"| {seed} | {a['busy_s']:.1f} | {t['busy_s']:.1f} | {ratio:.2f} | {100 * a['cleaned']:.1f} % | "
                     f"{100 * t['cleaned']:.1f} % | {a['arm_contacts']} / {t['arm_contacts']} | {a['rtf']:.2f} |")
    lines += ["", f"Median ratio {np.median(ratios):.2f} (range {ratios.min():.2f}–{ratios.max():.2f})."]
    text = "\n".join(lines) + "\n"
    write_atomic(args.out, text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

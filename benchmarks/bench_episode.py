"""Speed of full episodes, one at a time: 3-pass wipes and 3-pass sweeps with 40 lentils, and where the time goes.

No video or replay: the loop itself. `--episodes` seeds per task from `--seed-start` (each sweep's dirt is
its seed's first sampled table with at least 40 lentils, cut to 40; with `--scenario both_arms` the
whole table a campaign draws for the seed, as many lentils as it holds); `--frames cnn` (default, the
shipped estimator) or `truth` (the teacher's, no network). Writes benchmarks/episode_results.md: every episode's
real-time factor (simulated time over wall time, the build of the diagram excluded), each task's median
and slowest against the targets, and with `--profile` the top of a cProfile of each task's first episode.
Run it on an otherwise idle machine.

    .venv/bin/python benchmarks/bench_episode.py [--episodes 5] [--seed-start 7000] [--frames cnn] [--profile]
        [--scenario both_arms --out benchmarks/episode_results_both_arms.md]
"""

from __future__ import annotations

import argparse
import cProfile
import datetime
import io
import os
import platform
import pstats
import statistics
import subprocess
import warnings

import numpy as np

from icub_drake.config import load_scenario
from icub_drake.dirt.sampling import episode_dirt, sample_dirt
from icub_drake.dirt.spec import DirtSpec
from icub_drake.io import write_atomic
from icub_drake.estimators import make_estimator
from icub_drake.simulate import load_models, simulate_episode
from icub_drake.tasks import CLEANED_KEY

N_LENTILS = 40
# Real-time factor targets: sweep median and slowest, wipe slowest.
TARGETS = {"sweep": (0.5, 0.35), "wipe": (None, 1.2)}


def spec_for(task: str, seed: int, n_lentils: int = N_LENTILS) -> DirtSpec:
    rng = np.random.default_rng(seed)
    while True:
        spec = sample_dirt(rng, task)
        if task == "wipe" or len(spec.lentils) >= n_lentils:
            return spec if task == "wipe" else DirtSpec("sweep", lentils=spec.lentils[:n_lentils])


def _commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=5, help="episodes per task (default 5)")
    parser.add_argument("--seed-start", type=int, default=7000)
    parser.add_argument("--frames", choices=("cnn", "truth"), default="cnn")
    parser.add_argument("--passes", type=int, default=3)
    parser.add_argument("--tasks", default="wipe,sweep")
    parser.add_argument("--scenario", default="default", help="scenario name or YAML path (default: default)")
    parser.add_argument("--profile", action="store_true", help="profile each task's first episode")
    parser.add_argument("--no-lentil-rest", action="store_true",
                        help="never lock resting lentils (lentil_rest.LentilRest), to measure what locking saves")
    parser.add_argument("--out", default="benchmarks/episode_results.md")
    args = parser.parse_args()
    if args.episodes < 1:
        parser.error(f"--episodes {args.episodes}: expected at least 1")
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    scenario, models = load_scenario(args.scenario), load_models()
    command = ("`.venv/bin/python benchmarks/bench_episode.py --episodes "
               f"{args.episodes} --seed-start {args.seed_start} --frames {args.frames} --tasks {args.tasks}"
               f"{'' if args.scenario == 'default' else ' --scenario ' + args.scenario}"
               f"{' --profile' if args.profile else ''}{' --no-lentil-rest' if args.no_lentil_rest else ''}`")
    lines = [f"Measured {datetime.date.today()} on {platform.machine()}, {os.cpu_count()} cores, Python "
             f"{platform.python_version()}, commit {_commit()}; command {command}; {args.passes} passes, "
             f"{args.frames} frames, one episode at a time, no video or replay.", "",
             "| task | seed | dirt | passes made | simulated (s) | wall (s) | real-time factor | cleaned after the last pass |",
             "|---|---|---|---|---|---|---|---|"]
    rtf, profiles = {}, []
    for task in args.tasks.split(","):
        rtf[task] = []
        for k in range(args.episodes):
            seed = args.seed_start + k
            spec = (spec_for(task, seed) if not scenario.both_arms
                    else episode_dirt(task, seed=seed, arms=scenario.arms))
            estimator, uses_dirt = make_estimator(args.frames, task, scenario, seed)
            run = lambda: simulate_episode(scenario, spec, estimator, uses_dirt, models, passes=args.passes,  # noqa: E731
                                           seed=seed, progress=False, rest_lentils=not args.no_lentil_rest)
            if args.profile and k == 0:
                profiler = cProfile.Profile()
                metrics = profiler.runcall(run)
                stream = io.StringIO()
                pstats.Stats(profiler, stream=stream).sort_stats("tottime").print_stats(8)
                body = "\n".join(line for line in stream.getvalue().splitlines() if line.strip())
                profiles.append(f"### Profile: {task}, seed {seed} (top 8 by own time)\n\n```\n{body[body.find('ncalls'):]}\n```")
            else:
                metrics = run()
            key = CLEANED_KEY[task]
            dirt = "scribble" if task == "wipe" else f"{len(spec.lentils)} lentils"
            rtf[task].append(metrics["realtime_factor"])
            row = (f"| {task} | {seed} | {dirt} | {metrics['passes_used']} | {metrics['sim_time_s']:.1f} | "
                   f"{metrics['wall_time_s']:.1f} | {metrics['realtime_factor']:.2f} | {metrics['final'][key]:.1%} |")
            print(row, flush=True)
            lines.append(row)
    lines += ["", "| task | episodes | real-time factor, median | slowest | target (median, slowest) |", "|---|---|---|---|---|"]
    for task, values in rtf.items():
        median_target, slowest_target = TARGETS[task]
        target = f"≥ {median_target}×, ≥ {slowest_target}×" if median_target else f"—, ≥ {slowest_target}×"
        lines.append(f"| {task} | {len(values)} | {statistics.median(values):.2f}× | {min(values):.2f}× | {target} |")
    text = "\n".join(lines) + "\n" + ("\n" + "\n\n".join(profiles) + "\n" if profiles else "")
    print(text)
    write_atomic(args.out, text)


if __name__ == "__main__":
    main()

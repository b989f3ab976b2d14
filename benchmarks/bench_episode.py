"""Speed of full episodes: a 3-pass wipe and a 3-pass sweep with 40 lentils, and where the time goes.

Ground-truth frames (no network), no video or replay: the loop itself. Writes
benchmarks/episode_results.md with the real-time factors and the top of a cProfile of each episode.

    .venv/bin/python benchmarks/bench_episode.py [--passes 3] [--out benchmarks/episode_results.md]
"""

from __future__ import annotations

import argparse
import cProfile
import datetime
import io
import os
import platform
import pstats

import numpy as np

from icub_drake.config import load_scenario
from icub_drake.dirt.sampling import sample_dirt
from icub_drake.dirt.spec import DirtSpec
from icub_drake.io import write_atomic
from icub_drake.simulate import load_models, simulate_episode
from icub_drake.truth_frames import TruthEstimator


def spec_for(task: str, seed: int, n_lentils: int = 40) -> DirtSpec:
    rng = np.random.default_rng(seed)
    while True:
        spec = sample_dirt(rng, task)
        if task == "wipe" or len(spec.lentils) >= n_lentils:
            return spec if task == "wipe" else DirtSpec("sweep", lentils=spec.lentils[:n_lentils])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--passes", type=int, default=3)
    parser.add_argument("--out", default="benchmarks/episode_results.md")
    args = parser.parse_args()
    scenario, models = load_scenario(), load_models()
    lines = [f"Measured {datetime.date.today()} on {platform.machine()}, {os.cpu_count()} cores, Python "
             f"{platform.python_version()}; command `.venv/bin/python benchmarks/bench_episode.py`; "
             f"{args.passes} passes, ground-truth frames, no video or replay.", "",
             "| episode | simulated (s) | wall (s) | real-time factor | final cleaned |", "|---|---|---|---|---|"]
    profiles = []
    for task, seed in (("wipe", 21), ("sweep", 22)):
        spec = spec_for(task, seed)
        estimator = TruthEstimator(task, scenario.table.xyz[2], seed)
        profiler = cProfile.Profile()
        metrics = profiler.runcall(simulate_episode, scenario, spec, estimator, True, models, passes=args.passes,
                                   seed=seed, progress=False)
        key = "ink_removed_fraction" if task == "wipe" else "lentils_in_bin_fraction"
        label = "wipe" if task == "wipe" else f"sweep, {len(spec.lentils)} lentils"
        lines.append(f"| {label} | {metrics['sim_time_s']:.1f} | {metrics['wall_time_s']:.1f} | "
                     f"{metrics['realtime_factor']:.2f} | {metrics['final'][key]:.0%} |")
        stream = io.StringIO()
        pstats.Stats(profiler, stream=stream).sort_stats("tottime").print_stats(8)
        body = "\n".join(line for line in stream.getvalue().splitlines() if line.strip())
        profiles.append(f"### Profile: {label} (top 8 by own time)\n\n```\n{body[body.find('ncalls'):]}\n```")
    text = "\n".join(lines) + "\n\n" + "\n\n".join(profiles) + "\n"
    print(text)
    write_atomic(args.out, text)


if __name__ == "__main__":
    main()

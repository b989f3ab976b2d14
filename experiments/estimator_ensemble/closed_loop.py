"""Closed-loop sweeps driven by the mean of several networks' readings, or by one network, to see what
averaging networks trained on the same recipe buys where one network's figures depend on its training seed.

Runs, two episodes at a time, either the corners layout's copies (`benchmarks/sweep_layouts.py --layout
corners --copies N` draws the same ones) or the campaign's drawn-table sweeps (`icub-drake evaluate --task
sweep --appearance random --seed-start S`: the same scene, dirt and seeds), and prints one row per episode
and the count that ends with ≥ 90 % of the lentils in the bin after 3 passes.

    .venv/bin/python experiments/estimator_ensemble/closed_loop.py --ckpt A.safetensors [--ckpt B.safetensors ...]
        (--corners 6 | --drawn 5600-5649) [--workers 2]

With one --ckpt an episode is the same as the campaign's or the benchmark's (a check of this script).
"""

from __future__ import annotations

import argparse
import warnings
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from icub_drake.campaign.seeds import parse_seeds

REPO = Path(__file__).resolve().parents[2]
SUCCESS = 0.9


def episode(job: tuple) -> tuple:
    """job (kind, index, checkpoints) → (kind, index, in the bin after each pass, status)."""
    kind, index, checkpoints = job
    warnings.simplefilter("ignore")
    from icub_drake.appearance import episode_scene
    from icub_drake.config import load_scenario
    from icub_drake.dirt.sampling import jittered, sample_dirt
    from icub_drake.dirt.spec import load_dirt_spec
    from icub_drake.estimators import EpisodeTask
    from icub_drake.perception.estimator import load_estimator
    from icub_drake.simulate import load_models, simulate_episode

    from mean_of_networks import MeanOfNetworks

    networks = [load_estimator(c, num_threads=1) for c in checkpoints]
    reader = EpisodeTask(networks[0] if len(networks) == 1 else MeanOfNetworks(networks))
    if kind == "corners":
        scene, seed = load_scenario("default"), 1  # the benchmark's seed
        spec = load_dirt_spec(REPO / "tests" / "data" / "layouts" / "corners.json")
        if index:
            spec = jittered(spec, np.random.default_rng(index), 0.005)
    else:
        seed = index
        scene = episode_scene(load_scenario("default"), "random", seed)
        spec = sample_dirt(np.random.default_rng(seed), "sweep")
    metrics = simulate_episode(scene, spec, reader, False, load_models(), passes=3, seed=seed, video=False,
                               replay=False, progress=False)
    return kind, index, [p["lentils_in_bin_fraction"] for p in metrics["passes"]], metrics["status"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ckpt", action="append", required=True, help="a network (repeatable: their mean drives)")
    group = ap.add_mutually_exclusive_group(required=True)
    group.add_argument("--corners", type=int, metavar="N", help="the corners layout, copies 0 … N−1")
    group.add_argument("--drawn", type=parse_seeds, metavar="A-B", help="drawn-table sweeps of these seeds")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    for c in args.ckpt:
        if not Path(c).is_file():
            ap.error(f"--ckpt {c}: no such file; expected a checkpoint of `icub-drake train`")
    jobs = [("corners", k, args.ckpt) for k in range(args.corners)] if args.corners else \
        [("drawn", s, args.ckpt) for s in args.drawn]
    rows = []
    with get_context("spawn").Pool(args.workers) as pool:
        for kind, index, in_bin, status in pool.imap(episode, jobs):
            rows.append(in_bin[-1] if in_bin and status == "complete" else 0.0)
            print(f"{kind} {index}: in the bin after each pass {', '.join(f'{100 * v:.0f} %' for v in in_bin)}; "
                  f"{status}", flush=True)
    print(f"{sum(v >= SUCCESS for v in rows)} of {len(rows)} at ≥ {100 * SUCCESS:.0f} %; mean {100 * np.mean(rows):.0f} %; "
          f"networks: {', '.join(args.ckpt)}")


if __name__ == "__main__":
    main()

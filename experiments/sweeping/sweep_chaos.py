"""How much of a sweep episode's outcome is chance: the same episode with its lentils nudged by nanometres.

    .venv/bin/python experiments/sweeping/sweep_chaos.py --seeds 0-5 --nudges 3 [--frames truth|cnn] [--workers 2]

For each seed: the sweep dirt of `sample_dirt(default_rng(seed), "sweep")` as a campaign samples it, and
`--nudges` copies of it with every lentil moved by k nm along x (k = 1 … nudges); each runs a full
3-pass episode with the default scenario and the shipped models (`--frames truth`: the teacher's frames,
seeded by the seed as in a campaign; `cnn`: the shipped estimator). A nanometre is far below anything
the simulation resolves on purpose (the lentils are 2 mm, the time step 2 ms), so what the episodes
differ by is how far the contact dynamics amplify a last-digit difference — the same kind of difference a
CPU with other vector instructions or another library build makes. Prints Markdown: per seed the
lentils in the bin after each pass for every copy, the spread (max − min) after pass 3, and over all
seeds the standard deviation of the pass-3 fraction within a seed (pooled), against the spread across
seeds. ~50 s an episode.
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import os
import platform
import sys
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from icub_drake.campaign.seeds import parse_seeds

NUDGE_M = 1e-9


def episode(seed: int, nudge: int, frames: str) -> tuple[int, int, str, list[float]]:
    """(seed, nudge, status, in-bin fraction after each pass) of one episode."""
    import warnings

    warnings.simplefilter("ignore")
    from icub_drake.config import load_scenario
    from icub_drake.dirt.sampling import sample_dirt
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import load_models, simulate_episode

    scenario = load_scenario("default")
    spec = sample_dirt(np.random.default_rng(seed), "sweep")
    lentils = np.array(spec.lentils, dtype=float)
    lentils[:, 0] += nudge * NUDGE_M
    spec = dataclasses.replace(spec, lentils=lentils)
    estimator, uses_dirt = make_estimator(frames, "sweep", scenario, seed)
    m = simulate_episode(scenario, spec, estimator, uses_dirt, load_models(), passes=3, seed=seed,
                         video=False, replay=False, progress=False)
    return seed, nudge, m["status"], [p["lentils_in_bin_fraction"] for p in m["passes"]]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=parse_seeds, default="0-5")
    ap.add_argument("--nudges", type=int, default=3, help="nudged copies per seed (besides the campaign's dirt)")
    ap.add_argument("--frames", choices=("truth", "cnn"), default="truth")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args(argv)
    if args.nudges < 1:
        raise SystemExit(f"--nudges: expected at least 1, got {args.nudges}")
    seeds = args.seeds
    jobs = [(s, k) for s in seeds for k in range(args.nudges + 1)]
    results: dict[tuple[int, int], tuple[str, list[float]]] = {}
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        futures = [pool.submit(episode, s, k, args.frames) for s, k in jobs]
        for i, f in enumerate(futures, 1):
            s, k, status, fractions = f.result()
            results[(s, k)] = (status, fractions)
            print(f"[{i}/{len(jobs)}] seed {s} nudge {k} nm: {status} "
                  + " / ".join(f"{100 * v:.1f}" for v in fractions), file=sys.stderr, flush=True)

    cmd = "experiments/sweeping/sweep_chaos.py " + " ".join(argv if argv is not None else sys.argv[1:])
    print(f"`.venv/bin/python {cmd}` — {platform.platform()}, Python {platform.python_version()}, "
          f"{os.cpu_count()} cores, {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC; "
          f"frames: {args.frames}\n")
    print("| seed | " + " | ".join(f"+{k} nm" if k else "as sampled" for k in range(args.nudges + 1))
          + " | spread after pass 3 |")
    print("|---|" + "---|" * (args.nudges + 2))
    within, finals = [], []
    for s in seeds:
        cells, last = [], []
        for k in range(args.nudges + 1):
            status, fractions = results[(s, k)]
            if status == "complete" and len(fractions) == 3:
                cells.append(" / ".join(f"{100 * v:.0f}" for v in fractions))
                last.append(fractions[-1])
            else:
                cells.append(status)
        spread = f"{100 * (max(last) - min(last)):.1f} points" if len(last) > 1 else "—"
        print(f"| {s} | " + " | ".join(cells) + f" | {spread} |")
        if len(last) > 1:
            within.append(np.asarray(last) - np.mean(last))
            finals.append(np.mean(last))
    if within:
        dev = np.concatenate(within)
        dof = sum(len(w) - 1 for w in within)
        pooled = float(np.sqrt(np.sum(dev ** 2) / dof))
        across = f"{100 * float(np.std(finals, ddof=1)):.1f} points" if len(finals) > 1 else "—"
        print(f"\nCells: % of the lentils in the bin after pass 1 / 2 / 3. After pass 3, standard deviation within a "
              f"seed (pooled over {len(within)} seeds): {100 * pooled:.1f} points; of the seeds' means: {across}.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

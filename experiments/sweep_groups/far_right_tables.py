"""The sampler's tables whose first sweep aims at the far right corner: the teacher with and without its
far-right drop point (`teacher.FAR_RIGHT_DROP_Y`), the teacher's frames, 3 passes.

Seeds 9100–10099 of `dirt.sampling.sample_dirt(default_rng(seed), "sweep")` whose first target group
(`teacher.target_group`) has its centre in the far right corner (`teacher.FAR_RIGHT`): 27 of 1000.

    .venv/bin/python experiments/sweep_groups/far_right_tables.py [--count 10] [--workers 1]
"""

from __future__ import annotations

import argparse
import warnings
from concurrent.futures import ProcessPoolExecutor

from icub_drake.demonstrations.teacher import FAR_RIGHT  # as shipped, before a job sets it


def far_right_seeds(seeds) -> list[int]:
    import numpy as np

    from icub_drake.demonstrations.teacher import in_far_right, target_group
    from icub_drake.dirt.sampling import sample_dirt

    out = []
    for seed in seeds:
        lentils = sample_dirt(np.random.default_rng(seed), "sweep").points()
        if in_far_right(lentils[target_group(lentils)].mean(axis=0)):
            out.append(seed)
    return out


def run(seed: int, rule: str) -> tuple[int, str, list[int], str]:
    warnings.filterwarnings("ignore")
    import numpy as np

    from icub_drake.demonstrations import teacher as T

    # Set for every job: a worker process runs several. Without: no target is ever in that corner.
    T.FAR_RIGHT = (-np.inf, np.inf) if rule == "without" else FAR_RIGHT
    from icub_drake.config import load_scenario
    from icub_drake.dirt.sampling import sample_dirt
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import load_models, simulate_episode

    scenario = load_scenario("default")
    spec = sample_dirt(np.random.default_rng(seed), "sweep")
    estimator, uses_dirt = make_estimator("truth", "sweep", scenario, seed)
    m = simulate_episode(scenario, spec, estimator, uses_dirt, load_models(), passes=3, seed=seed, progress=False,
                         video=False, replay=False)
    return seed, rule, [round(100 * p["lentils_in_bin_fraction"]) for p in m["passes"]], m["status"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=10, help="the first COUNT such seeds")
    ap.add_argument("--workers", type=int, default=1)
    args = ap.parse_args(argv)
    seeds = far_right_seeds(range(9100, 10100))[: args.count]
    jobs = [(s, r) for s in seeds for r in ("without", "with")]
    print("| seed | without: pass 1 / 2 / 3 | with: pass 1 / 2 / 3 |")
    print("|---|---|---|")
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(run, *zip(*jobs)))
    for seed in seeds:
        a, b = (" / ".join(f"{v} %" for v in r[2]) for r in rows if r[0] == seed)
        print(f"| {seed} | {a} | {b} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

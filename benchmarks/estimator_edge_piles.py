"""Does the estimator call the lentils a sweep pass leaves along the table's edge "sweep"? (before passes 2, 3)

    .venv/bin/python benchmarks/estimator_edge_piles.py [--ckpt models/estimator/default.safetensors]

A sweep pushes the lentils it does not get into the bin up to the edge, where the sponge's reach ends
(`benchmarks/sweep_diagnosis.py`): a thin brown line along the edge, which the v2 network read as a
scribble. Probes (seeds 600-611): n lentils in a pile 3–17 mm from the edge (x in [−0.167, −0.153]),
spread 1–3 cm along it around a random y, no two overlapping; with `scattered`, three more lentils
anywhere in the workspace. Counts the "sweep" calls per setting.
"""

import argparse
import warnings

import numpy as np

from icub_drake.dirt.sampling import has_room
from icub_drake.dirt.spec import PUSHED_X_MAX, WORKSPACE, DirtSpec

SETTINGS = ((3, False), (6, False), (12, False), (24, False), (6, True))  # (lentils in the pile, 3 scattered)
SEEDS = range(600, 612)


def edge_pile(rng: np.random.Generator, n: int, scattered: bool) -> DirtSpec:
    y0, spread = rng.uniform(0.06, 0.22), rng.uniform(0.01, 0.03)
    placed: list = []
    while len(placed) < n + 3 * scattered:
        if len(placed) < n:
            p = np.array([rng.uniform(-0.167, PUSHED_X_MAX), np.clip(y0 + rng.normal(0, spread), *WORKSPACE.y)])
        else:
            p = np.array([rng.uniform(*WORKSPACE.x), rng.uniform(*WORKSPACE.y)])
        if has_room(placed, p):
            placed.append(p)
    return DirtSpec("sweep", lentils=np.array(placed), meta={"partly_cleaned": True})


if __name__ == "__main__":
    from icub_drake.eye_view import EyeView
    from icub_drake.perception import load_estimator

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ckpt", default="models/estimator/default.safetensors")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    view, est = EyeView(), load_estimator(args.ckpt, num_threads=1)
    print(f"`{args.ckpt}`\n\n| lentils in the pile | 3 scattered | called sweep |\n|---|---|---|")
    total = 0
    for n, scattered in SETTINGS:
        calls = [est(view.render(edge_pile(np.random.default_rng(seed), n, scattered)))[0] for seed in SEEDS]
        total += calls.count("sweep")
        print(f"| {n} | {'yes' if scattered else 'no'} | {calls.count('sweep')} / {len(calls)} |")
    print(f"\n{total} of {len(SETTINGS) * len(SEEDS)} called sweep")

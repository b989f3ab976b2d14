"""Does the estimator call the lentils a sweep pass leaves along the table's edge "sweep"? (before passes 2, 3)

    .venv/bin/python benchmarks/estimator_edge_piles.py [--ckpt models/estimator/default.safetensors] [--binned 15]

A sweep pushes the lentils it does not get into the bin up to the edge, where the sponge's reach ends
(`experiments/sweeping/sweep_diagnosis.py`): a thin brown line along the edge, which the v2 network read as a
scribble. Probes (seeds 600-611): n lentils in a pile 3–17 mm from the edge (x in [−0.167, −0.153]),
spread 1–3 cm along it around a random y (0.06–0.22, or 0.22–0.26 where a slide leaves its pile), no
two overlapping; with `scattered`, three more lentils
anywhere in the workspace. With ``--binned N``, N lentils lie in the bin as well (`dirt.partial.bin_positions`
around the pile's y, from a child generator: the table's lentils stay the same), as on a later look in an
episode. Counts the "sweep" calls per setting.
"""

import argparse
import warnings

import numpy as np

from icub_drake.dirt.partial import bin_positions
from icub_drake.dirt.sampling import has_room
from icub_drake.dirt.spec import PUSHED_X_MAX, WORKSPACE, DirtSpec

# (lentils in the pile, 3 scattered, pile centre's y range): the last three are the few lentils a good
# pass leaves past its slide's end, where the v4 network read them "wipe" (campaign seeds 11, 14)
ANYWHERE, PAST_SLIDE = (0.06, 0.22), (0.22, 0.26)
SETTINGS = ((3, False, ANYWHERE), (6, False, ANYWHERE), (12, False, ANYWHERE), (24, False, ANYWHERE),
            (6, True, ANYWHERE), (1, False, PAST_SLIDE), (2, False, PAST_SLIDE), (3, False, PAST_SLIDE))
SEEDS = range(600, 612)


def edge_pile(rng: np.random.Generator, n: int, scattered: bool, y_range=ANYWHERE, binned: int = 0) -> DirtSpec:
    y0, spread = rng.uniform(*y_range), rng.uniform(0.01, 0.03)
    placed: list = []
    while len(placed) < n + 3 * scattered:
        if len(placed) < n:
            p = np.array([rng.uniform(-0.167, PUSHED_X_MAX), np.clip(y0 + rng.normal(0, spread), *WORKSPACE.y)])
        else:
            p = np.array([rng.uniform(*WORKSPACE.x), rng.uniform(*WORKSPACE.y)])
        if has_room(placed, p):
            placed.append(p)
    in_bin = bin_positions(np.full(binned, y0), rng.spawn(1)[0]) if binned else None
    return DirtSpec("sweep", lentils=np.array(placed), meta={"partly_cleaned": True}, binned=in_bin)


if __name__ == "__main__":
    from icub_drake.eye_view import EyeView
    from icub_drake.perception import load_estimator

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ckpt", default="models/estimator/default.safetensors")
    parser.add_argument("--binned", type=int, default=0, help="lentils in the bin (0: an empty bin, as in the data set's images)")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    try:
        est = load_estimator(args.ckpt, num_threads=1)
    except (FileNotFoundError, ValueError) as exc:  # names the checkpoint and what was expected
        raise SystemExit(str(exc)) from None
    view = EyeView()
    print(f"`{args.ckpt}`, {args.binned} lentils in the bin\n\n| lentils in the pile | 3 scattered | pile centre y (m) | called sweep |\n|---|---|---|---|")
    total = 0
    for n, scattered, y_range in SETTINGS:
        calls = [est(view.render(edge_pile(np.random.default_rng(seed), n, scattered, y_range, args.binned)))[0] for seed in SEEDS]
        total += calls.count("sweep")
        print(f"| {n} | {'yes' if scattered else 'no'} | {y_range[0]}–{y_range[1]} | {calls.count('sweep')} / {len(calls)} |")
    print(f"\n{total} of {len(SETTINGS) * len(SEEDS)} called sweep")

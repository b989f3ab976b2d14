"""Does the shipped estimator still call a faint, partly wiped scribble "wipe"? (the table before passes 2, 3)

    .venv/bin/python benchmarks/estimator_faint_ink.py [--ckpt models/estimator/default.safetensors]

Renders sampled scribbles (seeds 500-511) cut to a fraction of their strokes and faded to a fraction of
their ink, with EyeView, and counts the "wipe" calls per setting.
"""

import argparse
import warnings

import numpy as np

from icub_drake.dirt.sampling import sample_dirt
from icub_drake.dirt.spec import DirtSpec, Scribble
from icub_drake.eye_view import EyeView
from icub_drake.perception import load_estimator

SETTINGS = ((0.15, 1.0), (0.15, 0.1), (0.3, 0.3), (0.1, 0.3), (0.2, 0.05))  # (ink amount, stroke fraction kept)
SEEDS = range(500, 512)

if __name__ == "__main__":
    warnings.simplefilter("ignore")
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ckpt", default="models/estimator/default.safetensors")
    args = parser.parse_args()
    try:
        est = load_estimator(args.ckpt, num_threads=1)
    except (FileNotFoundError, ValueError) as exc:  # names the checkpoint and what was expected
        raise SystemExit(str(exc)) from None
    view = EyeView()
    print("| ink left | strokes kept | called wipe |\n|---|---|---|")
    total = 0
    for amount, keep in SETTINGS:
        calls = []
        for seed in SEEDS:
            scribble = sample_dirt(np.random.default_rng(seed), "wipe").scribble
            strokes = tuple(s[: max(2, int(len(s) * keep))] for s in scribble.strokes)
            calls.append(est(view.render(DirtSpec("wipe", scribble=Scribble(strokes, 0.006, amount))))[0])
        total += calls.count("wipe")
        print(f"| {amount:.0%} | {keep:.0%} | {calls.count('wipe')} / {len(calls)} |")
    print(f"\n{total} of {len(SETTINGS) * len(SEEDS)} called wipe")

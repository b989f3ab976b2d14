"""What does a network aim at, look by look, on a hand-made layout, and what would the teacher have done?

Runs one 3-pass sweep of a layout of `tests/data/layouts/` (or a jittered copy, as
`benchmarks/sweep_layouts.py --copies` makes them) driven by a network, and prints for each look the
lentils then on the table, the network's three frames (x, y, θ) and the teacher's first two plans for
the same lentils, with each plan's mean position (m) and angle (rad) error to the network's frames
(`dagger.Shadow` records them; the teacher never drives).

    .venv/bin/python experiments/sweep_groups/later_looks.py [--layout corners] [--copy 0] [--ckpt CKPT] [--lentils]
"""

from __future__ import annotations

import argparse
import warnings
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
LAYOUTS = REPO / "tests" / "data" / "layouts"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--layout", default="corners", help="a layout of tests/data/layouts (default corners)")
    ap.add_argument("--copy", type=int, default=0, help="0: as written; k: the k-th jittered copy (±5 mm)")
    ap.add_argument("--ckpt", help="the network (default: the shipped one)")
    ap.add_argument("--lentils", action="store_true", help="also print the lentils on the table at each look")
    args = ap.parse_args()
    path = LAYOUTS / f"{args.layout}.json"
    if not path.is_file():
        ap.error(f"--layout {args.layout}: expected one of {sorted(p.stem for p in LAYOUTS.glob('*.json'))}")

    import numpy as np

    from icub_drake.config import load_scenario
    from icub_drake.dagger import Shadow, frame_errors
    from icub_drake.dirt.sampling import jittered
    from icub_drake.dirt.spec import load_dirt_spec
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import DEFAULT_CHECKPOINT, load_models, simulate_episode

    scene = load_scenario("default")
    spec = load_dirt_spec(path)
    if args.copy:
        spec = jittered(spec, np.random.default_rng(args.copy), 0.005)
    reader, _ = make_estimator("cnn", "sweep", scene, 1, checkpoint=args.ckpt or str(DEFAULT_CHECKPOINT))
    shadow = Shadow(reader, scene.table.xyz[2], seed=1, redraws=2)
    with warnings.catch_warnings():  # the trajectory source's clipping notices
        warnings.simplefilter("ignore")
        metrics = simulate_episode(scene, spec, shadow, True, load_models(), passes=3, seed=1, video=False,
                                   replay=False, progress=False)
    for k, look in enumerate(shadow.looks, 1):
        after = metrics["passes"][k - 1]["lentils_in_bin_fraction"]
        print(f"look {k}: read {look['task']}, {look['n']} lentils on the table; in the bin after the pass {100 * after:.0f} %")
        if args.lentils and look["lentils"] is not None:
            print("  lentils :", np.round(look["lentils"], 3).tolist())
        print("  network :", np.round(look["frames"], 3).tolist())
        for plan, _ in look["plans"]:
            pos, ang = frame_errors(look["frames"], plan)
            print("  teacher :", np.round(plan, 3).tolist(), f"(off by {100 * pos:.1f} cm, {ang:.2f} rad)")


if __name__ == "__main__":
    main()

"""Where a sweep's first pass leaves the lentils it does not get into the bin: the rules of
`dirt.partial.partly_swept` are read off this.

    .venv/bin/python experiments/sweeping/sweep_leftovers.py --seeds 0-11 [--tpgmm NPZ]

For each seed: the sweep dirt `sample_dirt(default_rng(seed), "sweep")`, the teacher's frames (`truth`),
the shipped TP-GMMs (or `--tpgmm`), one pass (`sweep_diagnosis.first_pass`). A lentil is "left" when it
moved ≥ 5 mm and is still on the table, and "piled" when it is left within 4 cm of the edge (x > −0.19). Prints, per seed, the teacher's stroke heading
and end, the fraction in the bin and the left lentils; then, over all seeds, where the piled ones
lie in x and past the stroke's end in y (percentiles). ~40 s a seed.
"""

from __future__ import annotations

import argparse
import platform
import warnings

import numpy as np

from sweep_diagnosis import first_pass  # the script's directory is first on sys.path

from icub_drake.campaign.seeds import parse_seeds

PILED_X = -0.19


def leftovers(seed: int, tpgmm: str | None) -> dict:
    from icub_drake.config import load_scenario
    from icub_drake.demonstrations.teacher import Teacher
    from icub_drake.dirt.sampling import sample_dirt
    from icub_drake.episode import lentil_fractions

    # The plan TruthEstimator makes first: same dirt, same seed.
    spec = sample_dirt(np.random.default_rng(seed), "sweep")
    plan = Teacher(load_scenario().table.xyz[2]).plan(spec, np.random.default_rng(seed))
    r = first_pass(seed, tpgmm)
    before, after = r["before"], r["after"]
    left = r["on_table"] & (np.linalg.norm(after[:, :2] - before[:, :2], axis=1) >= 0.005)
    end = [s for s in plan.segments if s.kind == "stroke"][-1].end[:2]
    return {"seed": seed, "n": len(before), "in_bin": lentil_fractions(r["episode"], r["context"])[0],
            "heading": plan.params["heading"], "drop_y": plan.params["drop_y"], "end": end,
            "left_xy": after[left, :2]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="0-11", help="a range a-b or a comma list")
    parser.add_argument("--tpgmm", default=None, help="TP-GMMs npz (default: the shipped models/estimator/tpgmm.npz)")
    args = parser.parse_args()
    seeds = parse_seeds(args.seeds)
    warnings.simplefilter("ignore")
    tp = f" --tpgmm {args.tpgmm}" if args.tpgmm else ""
    print(f"`.venv/bin/python experiments/sweeping/sweep_leftovers.py --seeds {args.seeds}{tp}` ({platform.machine()})\n")
    print("| seed | lentils | in the bin | heading | stroke end (x, y) | left | piled |\n|---|---|---|---|---|---|---|")
    piled = []
    total_left = 0
    for seed in seeds:
        r = leftovers(seed, args.tpgmm)
        xy = r["left_xy"]
        p = xy[xy[:, 0] > PILED_X]
        total_left += len(xy)
        piled += [(x, y - r["end"][1]) for x, y in p]
        print(f"| {seed} | {r['n']} | {100 * r['in_bin']:.0f} % | {np.degrees(r['heading']):.0f}° | "
              f"({r['end'][0]:.3f}, {r['end'][1]:.3f}) | {len(xy)} | {len(p)} |", flush=True)
    piled = np.array(piled).reshape(-1, 2)
    print(f"\n{len(piled)} of {total_left} left lentils piled (x > {PILED_X})")
    if len(piled):
        print(f"piled x: {piled[:, 0].min():.3f} to {piled[:, 0].max():.3f}; y past the stroke's end, "
              f"10th / 50th / 90th percentile: " + " / ".join(f"{100 * v:.1f}" for v in np.percentile(piled[:, 1], [10, 50, 90])) + " cm")


if __name__ == "__main__":
    main()

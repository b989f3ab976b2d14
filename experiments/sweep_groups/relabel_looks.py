"""Label a folder of DAgger looks (`icub-drake dagger-looks`) again with the present teacher.

A look file holds the lentils on the table at that look and the teacher's `redraws` plans for them,
drawn from one generator per episode (`dagger.Shadow`: seeded by the episode's seed, 8 plans per look in
look order). The network that drove the episode, not the teacher, decides what the table shows, so a
changed teacher changes only the labels: this replays the draws on the stored lentils and writes the
folder again (images copied). On an unchanged teacher it reproduces every stored plan to 1e-4 (the
stored lentils are rounded to 1 µm); the looks whose plans change are printed.

    .venv/bin/python experiments/sweep_groups/relabel_looks.py runs/looks/sweep runs/looks/sweep_relabelled
"""

from __future__ import annotations

import argparse
import json
import shutil
import warnings
from pathlib import Path

import numpy as np

REDRAWS = 8  # `icub-drake dagger-looks --redraws`' default, with which the looks were recorded


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("src", type=Path, help="a folder of sweep looks")
    ap.add_argument("dst", type=Path, help="where to write the relabelled folder (new)")
    args = ap.parse_args(argv)
    warnings.filterwarnings("ignore")
    from icub_drake.config import load_scenario
    from icub_drake.dirt.spec import DirtSpec
    from icub_drake.truth_frames import teacher_frames

    if args.dst.exists():
        ap.error(f"{args.dst} exists; expected a new folder")
    looks: dict[int, list] = {}
    for f in args.src.glob("seed*_look*.json"):
        d = json.loads(f.read_text())
        if d["task"] != "sweep":
            ap.error(f"{f}: task {d['task']!r}; expected sweep looks (a wipe's look keeps no ink to replay)")
        looks.setdefault(d["seed"], []).append(d)
    tmp = args.dst.with_name(args.dst.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    z = load_scenario("default").table.xyz[2]
    changed = 0
    for seed, items in sorted(looks.items()):
        rng = np.random.default_rng(seed)
        for d in sorted(items, key=lambda d: d["look"]):
            plans = []
            if d["lentils"] is not None:
                spec = DirtSpec("sweep", lentils=np.array(d["lentils"]))
                for _ in range(REDRAWS):
                    try:
                        plans.append(teacher_frames(spec, z, rng)[0].round(5).tolist())
                    except ValueError:
                        break
            old = d["teacher_frames"]
            if len(old) != len(plans) or (old and np.abs(np.array(old) - np.array(plans)).max() > 2e-4):
                changed += 1
                print(f"seed{seed}_look{d['look']}: drop {np.round(old[0][2][:2], 3).tolist() if old else None}"
                      f" -> {np.round(plans[0][2][:2], 3).tolist() if plans else None}")
            d["teacher_frames"] = plans
            (tmp / f"seed{seed}_look{d['look']}.json").write_text(json.dumps(d))
    for f in args.src.glob("*.png"):
        shutil.copy2(f, tmp / f.name)
    tmp.rename(args.dst)
    print(f"{changed} of {sum(map(len, looks.values()))} looks relabelled; wrote {args.dst}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""The frame estimator on tables it was not trained on: per family of randomised appearance, the test
split's position and angle AME and task accuracy, against the plain table's, for one or more checkpoints.

    .venv/bin/python benchmarks/appearance_families.py [--count 200] [--seed 11] [--ckpt A.safetensors --ckpt B.safetensors]
        [--view canonical --view camera] [--data runs/appearance_families] [--out benchmarks/appearance_families.md]

For each family (plain, texture, light, distractors, pose, height, all) it generates `count` demonstrations
with `icub-drake demos --seed SEED [--randomize FAMILY]` into `data` (kept, so a rerun with another
checkpoint reuses them; one seed gives every family the same dirt and plans, so the families differ in
their look alone, and with the table's height in where the plan was made), then scores each checkpoint
with `icub-drake evaluate-estimator --split test --view VIEW` for each view (canonical: the image carried
to the default head pose and table height first, as an episode's estimator reads it; camera: as it is)
and writes the table: each figure with its ratio to the plain table's (the target: within 1.25×).
"""

from __future__ import annotations

import argparse
import datetime
import json
import platform
import sys
from pathlib import Path

FAMILIES = ("plain", "texture", "light", "distractors", "pose", "height", "all")


def _cli(argv: list[str]) -> None:
    from icub_drake.cli import main

    print("icub-drake " + " ".join(argv), flush=True)
    if main(argv):
        raise SystemExit(f"icub-drake {argv[0]} failed")


def main(argv=None) -> int:
    from icub_drake.config import DEFAULT_CHECKPOINT

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=200, help="demonstrations per family (default: 200)")
    parser.add_argument("--seed", type=int, default=11, help="their data-set seed (default: 11, never trained on)")
    parser.add_argument("--ckpt", action="append", default=None,
                        help="a checkpoint to score, repeatable (default: the shipped one)")
    parser.add_argument("--view", action="append", choices=("canonical", "camera"), default=None,
                        help="how each checkpoint reads the images, repeatable (default: canonical)")
    parser.add_argument("--data", type=Path, default=Path("runs/appearance_families"),
                        help="where the data sets go (default: runs/appearance_families)")
    parser.add_argument("--out", type=Path, default=Path("benchmarks/appearance_families.md"),
                        help="the results table (default: benchmarks/appearance_families.md)")
    args = parser.parse_args(argv)
    readers = [(ckpt, view) for ckpt in (args.ckpt or [str(DEFAULT_CHECKPOINT)]) for view in (args.view or ["canonical"])]
    figures: dict[tuple[str, tuple[str, str]], dict] = {}
    for family in FAMILIES:
        data = args.data / f"{family}_{args.count}_seed{args.seed}"
        extra = [] if family == "plain" else ["--randomize", family]
        _cli(["demos", "--count", str(args.count), "--seed", str(args.seed), "--out", str(data), "--no-progress", *extra])
        for k, (ckpt, view) in enumerate(readers):
            scored = data / f"eval_{k}_{Path(ckpt).stem}_{view}"
            _cli(["evaluate-estimator", "--dataset", str(data), "--split", "test", "--ckpt", ckpt, "--view", view,
                  "--out", str(scored)])
            r = json.loads((scored / "results.json").read_text())
            figures[family, (ckpt, view)] = {"pos": r["position_ame_m"][-1], "ang": r["angle_ame_rad"][-1],
                                     "task": r["task_accuracy"], "n": r["n"]}
    lines = [f"Frame estimator per family of appearance, test split of {args.count} demonstrations per family "
             f"(seed {args.seed}), {datetime.date.today()}, {platform.machine()}, "
             f"{platform.system()} {platform.release()}.", "",
             f"`{' '.join(['.venv/bin/python', 'benchmarks/appearance_families.py', *sys.argv[1:]])}`", "",
             "Mean position AME (m) / angle AME (rad) / task accuracy; in brackets the ratios of the AMEs to the "
             "plain table's with the same checkpoint (target: ≤ 1.25).", "",
             "| family | n | " + " | ".join(f"`{c}`, {v} view" for c, v in readers) + " |",
             "|---|---|" + "---|" * len(readers)]
    for family in FAMILIES:
        cells = []
        for reader in readers:
            f, p = figures[family, reader], figures["plain", reader]
            cells.append(f"{f['pos']:.4f} / {f['ang']:.3f} / {f['task']:.1%} (×{f['pos'] / p['pos']:.2f}, ×{f['ang'] / p['ang']:.2f})")
        lines.append(f"| {family} | {figures[family, readers[0]]['n']} | " + " | ".join(cells) + " |")
    from icub_drake.io import write_atomic

    write_atomic(args.out, "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

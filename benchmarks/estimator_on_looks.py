"""Checkpoints scored on the closed loop's own tables: the looks `icub-drake dagger-looks` recorded, with
the teacher's plans for each.

    .venv/bin/icub-drake dagger-looks --task sweep --seeds 2050-2059 --out runs/looks
    .venv/bin/python benchmarks/estimator_on_looks.py runs/looks --ckpt A --ckpt B

The test split's figures (models/estimator/README.md) are on generated tables; these are on the tables
the driving checkpoint's own passes left, on the machine that ran them (a sweep's last digits differ
between CPUs). Per checkpoint: the task read right on first and later looks, and the position and angle
error of its frames against the teacher's first plan and the closest of its redraws (the floor of what
an image can tell). Each checkpoint reads each look alone. Prints Markdown; seconds.
"""

from __future__ import annotations

import argparse
from pathlib import Path


def main(argv=None) -> int:
    from icub_drake.dagger import score_looks
    from icub_drake.perception.estimator import load_estimator
    from icub_drake.simulate import DEFAULT_CHECKPOINT

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("looks", type=Path, help="a folder `icub-drake dagger-looks` wrote")
    ap.add_argument("--ckpt", action="append", help="checkpoint to score (repeatable; default: the shipped one)")
    args = ap.parse_args(argv)
    ckpts = args.ckpt or [str(DEFAULT_CHECKPOINT)]
    missing = [c for c in ckpts if not Path(c).is_file()]
    if missing:
        raise SystemExit(f"--ckpt {missing[0]}: no such file")
    print(score_looks(args.looks, {c: load_estimator(c, num_threads=1) for c in ckpts}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

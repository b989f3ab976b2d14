"""What estimators read on the looks of real episodes: each run folder's ``look_<k>.png`` through each checkpoint.

    .venv/bin/python benchmarks/estimator_looks.py RUN_DIR [RUN_DIR ...] \
        --ckpt models/estimator/default.safetensors [--ckpt runs/other/default.safetensors]

A run folder is what `icub-drake simulate --out DIR` writes (metrics.json + look_<k>.png, the images as the
estimator got them). The probes of `estimator_edge_piles.py` draw the dirt by rule; these are the tables
the closed loop really left. Prints Markdown: per look, the true task, what the episode's own estimator
read, and each checkpoint's P(sweep); then per checkpoint the looks read right.
"""

from __future__ import annotations

import argparse
import json
import warnings
from pathlib import Path

import numpy as np


def looks(run: Path) -> list[tuple[int, np.ndarray]]:
    """[(k, image (240, 320, 3) uint8)] of a run folder, in pass order."""
    import cv2

    found = sorted(run.glob("look_*.png"), key=lambda p: int(p.stem.split("_")[1]))
    return [(int(p.stem.split("_")[1]), cv2.cvtColor(cv2.imread(str(p)), cv2.COLOR_BGR2RGB)) for p in found]


def main() -> None:
    from icub_drake.perception import load_estimator
    from icub_drake.perception.data import TASKS

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--ckpt", action="append", required=True, help="a checkpoint (repeat to compare)")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    try:
        estimators = [load_estimator(c, num_threads=2) for c in args.ckpt]
    except (FileNotFoundError, ValueError) as exc:  # names the checkpoint and what was expected
        raise SystemExit(str(exc)) from None
    sweep = TASKS.index("sweep")
    print("| run | look | true task | read in the run | " + " | ".join(f"P(sweep) `{c}`" for c in args.ckpt) + " |")
    print("|---|---|---|---|" + "---|" * len(args.ckpt))
    right = np.zeros(len(args.ckpt), int)
    n = 0
    for run in args.runs:
        metrics_path = run / "metrics.json"
        if not metrics_path.is_file():
            raise SystemExit(f"{run}: no metrics.json (expected a run folder written by icub-drake simulate --out)")
        metrics = json.loads(metrics_path.read_text())
        images = looks(run)
        if not images:
            raise SystemExit(f"{run}: no look_<k>.png (written by icub-drake simulate)")
        for k, image in images:
            p = [float(e.predict(image[None])["task_prob"][0, sweep]) for e in estimators]
            truth = metrics["task_true"]
            right += np.array([(q >= 0.5) == (truth == "sweep") for q in p])
            n += 1
            read = metrics["task_predicted"][k - 1] if k <= len(metrics["task_predicted"]) else "—"
            print(f"| {run.name} | {k} | {truth} | {read} | " + " | ".join(f"{q:.3f}" for q in p) + " |")
    print()
    for c, r in zip(args.ckpt, right):
        print(f"- `{c}`: {r} of {n} looks read right")


if __name__ == "__main__":
    main()

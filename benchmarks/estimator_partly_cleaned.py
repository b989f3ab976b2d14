"""The shipped estimator on fresh and on partly cleaned tables of a data set's split (task accuracy, AMEs).

    .venv/bin/python benchmarks/estimator_partly_cleaned.py --dataset datasets/icub1000 --split test

The robot looks again before passes 2 and 3, at what the earlier passes left: this splits the test
figures by `demo.json`'s ``partly_cleaned`` to show how the estimator reads those tables.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import cv2
import numpy as np

from icub_drake.learning.metrics import frame_errors
from icub_drake.perception import load_estimator


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dataset", default="datasets/icub1000")
    parser.add_argument("--split", default="test")
    parser.add_argument("--ckpt", default="models/estimator/default.safetensors")
    args = parser.parse_args()
    est = load_estimator(args.ckpt, num_threads=1)
    groups: dict[str, list] = {"fresh": [], "partly cleaned": []}
    for path in sorted(Path(args.dataset, "demos").glob("*/demo.json")):
        record = json.loads(path.read_text())
        if record["split"] != args.split:
            continue
        image = cv2.cvtColor(cv2.imread(str(path.with_name("image.png"))), cv2.COLOR_BGR2RGB)
        task, frames = est(image)
        pos, ang = frame_errors(frames, np.array(record["frames"]))
        groups["partly cleaned" if record.get("partly_cleaned") else "fresh"].append(
            (task == record["task"], pos.mean(), ang.mean(), record["task"]))
    print(f"| {args.split} tables | n | task accuracy | misread | position AME (m) | angle AME (rad) |")
    print("|---|---|---|---|---|---|")
    for name, rows in groups.items():
        if rows:
            wrong = [r[3] for r in rows if not r[0]]
            print(f"| {name} | {len(rows)} | {np.mean([r[0] for r in rows]):.1%} | {', '.join(wrong) or 'none'} | "
                  f"{np.mean([r[1] for r in rows]):.4f} | {np.mean([r[2] for r in rows]):.3f} |")


if __name__ == "__main__":
    main()

"""The sweep frames' position error of each checkpoint on a data set's test split, per lentil layout and
per kind of table (fresh, partly swept, partly swept with 8 lentils or fewer).

    .venv/bin/python experiments/sweep_layout_errors/per_layout.py --dataset datasets/v8 --ckpt A.safetensors [--ckpt B ...]

Prints one table: rows layout × kind, a column of mean position error (cm, the three frames' mean) per
checkpoint.
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path

import numpy as np


def main() -> None:
    import cv2

    from icub_drake.demonstrations.dataset import load_dataset
    from icub_drake.perception import load_estimator

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--dataset", type=Path, required=True)
    parser.add_argument("--ckpt", action="append", required=True)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    records = [r for r in load_dataset(args.dataset) if r["split"] == "test" and r["task"] == "sweep"]
    images = np.stack([cv2.cvtColor(cv2.imread(str(Path(r["folder"]) / "image.png")), cv2.COLOR_BGR2RGB)
                       for r in records])
    truth = np.array([r["frames"] for r in records])
    keys = []
    for r in records:
        n = len(json.loads((Path(r["folder"]) / "dirt.json").read_text())["lentils"])
        kind = "fresh" if not r["partly_cleaned"] else "partly swept, ≤ 8 left" if n <= 8 else "partly swept"
        keys.append((r["layout"], kind))
    columns = []
    for ckpt in args.ckpt:
        frames = load_estimator(ckpt, num_threads=args.threads).predict(images)["frames"]
        err = np.linalg.norm(frames[:, :, :2] - truth[:, :, :2], axis=-1).mean(-1)
        by = defaultdict(list)
        for k, e in zip(keys, err):
            by[k].append(e)
        columns.append(by)
    print("| layout | table | n | " + " | ".join(Path(c).stem if Path(c).stem != "default" else str(c) for c in args.ckpt) + " |")
    print("|---|---|---|" + "---|" * len(args.ckpt))
    for k in sorted(columns[0]):
        print(f"| {k[0]} | {k[1]} | {len(columns[0][k])} | " +
              " | ".join(f"{100 * np.mean(c[k]):.2f} cm" for c in columns) + " |")
    print("| all | | " + str(len(records)) + " | " +
          " | ".join(f"{100 * np.mean([e for v in c.values() for e in v]):.2f} cm" for c in columns) + " |")


if __name__ == "__main__":
    main()

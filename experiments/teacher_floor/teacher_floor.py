"""The floor of a data set for any image-only estimator: how much the teacher's own random choices move the frames.

    .venv/bin/python experiments/teacher_floor/teacher_floor.py --dataset datasets/icub1000 --split test --redraws 12

For every demo of the split, the teacher plans its dirt (`dirt.json`) again `--redraws` times with fresh
random choices (speed, overshoot, glide-in direction, jitter; the decisions the image fixes stay fixed),
and the post-processed frames are compared with the best single guess for them: the mean position and the
circular mean heading of the redraws. The mean error of the redraws to that guess is the error an
estimator that sees only the dirt cannot avoid (a lower bound up to the guess: the mean is not the exact
minimiser of the mean distance). Pure numpy; ~1 s per 100 demos. Prints a Markdown table, writes
``experiments/teacher_floor/teacher_floor_<split>.md``.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
from pathlib import Path

import numpy as np

from icub_drake.config import load_scenario
from icub_drake.dirt.spec import load_dirt_spec
from icub_drake.io import write_atomic
from icub_drake.truth_frames import teacher_frames


def wrapped(a):
    return np.abs((np.asarray(a) + np.pi) % (2 * np.pi) - np.pi)


def floor_of(spec, table_z: float, redraws: int, seed: int) -> tuple[np.ndarray, np.ndarray] | None:
    """(position error (3,), angle error (3,)) of the redraws to their best guess; None if unplannable."""
    frames = []
    for k in range(redraws):
        try:
            frames.append(teacher_frames(spec, table_z, np.random.default_rng([seed, k]))[0])
        except ValueError:
            continue
    if len(frames) < 2:
        return None
    f = np.array(frames)  # (n, 3 frames, 3)
    guess_xy = f[:, :, :2].mean(0)
    guess_theta = np.arctan2(np.sin(f[:, :, 2]).mean(0), np.cos(f[:, :, 2]).mean(0))
    return (np.linalg.norm(f[:, :, :2] - guess_xy, axis=-1).mean(0), wrapped(f[:, :, 2] - guess_theta).mean(0))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dataset", default="datasets/icub1000")
    parser.add_argument("--split", default="test")
    parser.add_argument("--redraws", type=int, default=12)
    args = parser.parse_args()
    root = Path(args.dataset)
    manifest = json.loads((root / "manifest.json").read_text())
    table_z = load_scenario(manifest["scenario"]).table.xyz[2]
    rows = {"wipe": [], "sweep": []}
    for entry in manifest["demos"]:
        if entry["split"] != args.split:
            continue
        spec = load_dirt_spec(root / "demos" / entry["id"] / "dirt.json")
        out = floor_of(spec, table_z, args.redraws, int(entry["id"]))
        if out is not None:
            rows[entry["task"]].append(out)
    lines = [f"`.venv/bin/python experiments/teacher_floor/teacher_floor.py --dataset {args.dataset} --split {args.split} "
             f"--redraws {args.redraws}` ({datetime.date.today()}, {platform.machine()}, {os.cpu_count()} cores)", "",
             "| split subset | n | position floor (m), initial / intermediate / final / mean | angle floor (rad), same |",
             "|---|---|---|---|"]
    everything = [r for task in rows for r in rows[task]]
    for name, rs in (*rows.items(), ("both", everything)):
        pos = np.array([r[0] for r in rs])
        ang = np.array([r[1] for r in rs])
        fmt = lambda a: " / ".join(f"{v:.4f}" for v in (*a.mean(0), a.mean()))  # noqa: E731
        lines.append(f"| {name} | {len(rs)} | {fmt(pos)} | {fmt(ang)} |")
    text = "\n".join(lines) + "\n"
    print(text)
    write_atomic(f"experiments/teacher_floor/teacher_floor_{args.split}.md", text)


if __name__ == "__main__":
    main()

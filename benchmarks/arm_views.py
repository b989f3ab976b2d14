"""How a network reads each half of the whole table through its arm's view, beside its own view.

Whole-table tables are drawn (`dirt.whole_table.sample_whole_table`, seeds from --seed) and rendered in the
both-arm station (models/scenarios/both_arms.yaml). For each half that holds dirt, the teacher's frames of
that half (`dirt.whole_table.split`; the left half mirrored, as the right arm would see it) are the truth,
and the network reads the arm's view of the image (`CanonicalView.of(scenario, side=...)`: the right half,
or the left half mirrored, in the default scenario's view, the other half painted over). Beside it, the
same half's dirt (mirrored for the left) on the default station, in the network's own view: what the
network does where it was trained. Errors as the estimator's table (position and angle AME over the three
frames, task accuracy), per task, half and placement.

    .venv/bin/python benchmarks/arm_views.py [--tables 40] [--seed 9000] [--ckpt CKPT] [--out benchmarks/arm_views.md]

--ckpt: the network to read with (default: the whole table's, `config.default_checkpoint` of the both-arm
scenario); `--ckpt models/estimator/default.safetensors` reads with the right arm's strip's.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

import numpy as np

from icub_drake.config import DATA_ROOT, default_checkpoint, load_scenario
from icub_drake.dirt.whole_table import mirror_spec, sample_whole_table, split
from icub_drake.eye_view import EyeView
from icub_drake.io import write_atomic
from icub_drake.learning.metrics import frame_errors
from icub_drake.perception.canonical_view import CanonicalView
from icub_drake.perception.estimator import load_estimator
from icub_drake.tasks import TASKS
from icub_drake.truth_frames import teacher_frames


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tables", type=int, default=40, help="tables per task (default 40)")
    parser.add_argument("--seed", type=int, default=9000, help="the first table's seed (default 9000)")
    parser.add_argument("--ckpt", type=Path, help="the network (default: the both-arm scenario's shipped one)")
    parser.add_argument("--out", type=Path, default=Path("benchmarks/arm_views.md"))
    args = parser.parse_args(argv)
    both, default = load_scenario("both_arms"), load_scenario("default")
    args.ckpt = args.ckpt or default_checkpoint(both)
    views = {side: CanonicalView.of(both, side=side) for side in ("right", "left")}
    eye_both, eye_default = EyeView(both), EyeView(default)
    network = load_estimator(args.ckpt, num_threads=1)
    table_z = both.table.xyz[2]
    rows = []  # (task, side, placement, view, position AME, angle AME, task right)
    start = time.time()
    for task in TASKS:
        for seed in range(args.seed, args.seed + args.tables):
            rng = np.random.default_rng(seed)
            spec = sample_whole_table(rng, task)
            image = eye_both.render(spec)
            for side, half in split(spec).items():
                if half is None:
                    continue
                own = half if side == "right" else mirror_spec(half)  # as the right arm sees it
                try:
                    truth, _ = teacher_frames(own, table_z, np.random.default_rng(seed))
                except ValueError:
                    continue  # no reachable teacher plan for this half: nothing to compare with
                for view, img in (("arm view", views[side](image)), ("own view", eye_default.render(own))):
                    prob, frames = network.read(img)
                    pos, ang = frame_errors(frames[None], truth[None])
                    rows.append((task, side, spec.meta["placement"], view, float(pos.mean()), float(ang.mean()),
                                 TASKS[int(np.argmax(prob))] == task))
    elapsed = time.time() - start
    text = _report(rows, args, elapsed)
    write_atomic(args.out, text)
    print(text)
    return 0


def _report(rows, args, elapsed) -> str:
    lines = [
        f"# The network `{_shown(args.ckpt)}` on each half of the whole table",
        "",
        f"`.venv/bin/python benchmarks/arm_views.py --tables {args.tables} --seed {args.seed} "
        f"--ckpt {_shown(args.ckpt)}` "
        f"({args.tables} tables per task, seeds {args.seed}–{args.seed + args.tables - 1}; {platform.machine()}, "
        f"{os.cpu_count()} cores; {elapsed:.0f} s). \"arm view\": the half read in the both-arm station through "
        "its arm's view; \"own view\": the same dirt (the left half mirrored) on the default station. Truth: "
        "the teacher's frames of that half.",
        "",
        "| task | half | placement | view | halves | position AME | angle AME | task accuracy |",
        "|---|---|---|---|---|---|---|---|",
    ]
    keys = sorted({r[:4] for r in rows}, key=lambda k: (k[0], k[1] != "right", k[2], k[3]))
    groups = [(task, side, "all", view) for task in TASKS for side in ("right", "left") for view in ("arm view", "own view")]
    for key in keys + groups:
        sel = [r for r in rows if r[0] == key[0] and r[1] == key[1] and (key[2] == "all" or r[2] == key[2]) and r[3] == key[3]]
        if not sel:
            continue
        pos, ang, ok = (np.array([r[i] for r in sel]) for i in (4, 5, 6))
        name = f"**{key[2]}**" if key[2] == "all" else key[2]
        lines.append(f"| {key[0]} | {key[1]} | {name} | {key[3]} | {len(sel)} | {100 * pos.mean():.2f} cm | "
                     f"{ang.mean():.3f} rad | {100 * ok.mean():.1f} % |")
    return "\n".join(lines) + "\n"


def _shown(path: Path) -> str:
    """`path` relative to the checkout where it lies in it."""
    path = Path(path).resolve()
    return str(path.relative_to(DATA_ROOT)) if path.is_relative_to(DATA_ROOT) else str(path)


if __name__ == "__main__":
    raise SystemExit(main())

"""Mirrored right-arm demonstrations against demonstrations recorded with the left arm itself.

The paper speculates that "demonstrations recorded using the right arm" could "train the system on the left
one". Here, for each task, the teacher plans `--demos` demonstrations for dirt drawn from `--seed` in the
right arm's workspace, which is the left arm's workspace in the left arm's own (mirrored) frame. Each plan
is recorded twice: by the right arm (`Recorder(default)`: the mirrored demonstration, as the left arm's
skill would be learnt from the right's), and by the left arm itself on its side of the table
(`Recorder(both_arms, side="left")`, its own kinematics and IK), the recording then mirrored into the left
arm's frame. Both go through the paper's post-processing; TP-GMMs (K = 5) are fitted on the first
`--fit` of each kind; the rest of the left-recorded demonstrations are the test set, reproduced from their
true frames by each model (trajectory AME, as the estimator's table), and by the shipped TP-GMMs (fitted on
the data set's right-arm demonstrations).

    .venv/bin/python benchmarks/left_arm_demos.py [--demos 100] [--fit 70] [--seed 7000] [--out benchmarks/left_arm_demos.md]
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

import numpy as np

from icub_drake.config import DEFAULT_TPGMM, load_scenario
from icub_drake.demonstrations.recording import Recorder, RecordingError, postprocess
from icub_drake.demonstrations.teacher import Teacher
from icub_drake.dirt.sampling import sample_dirt
from icub_drake.io import write_atomic
from icub_drake.learning.metrics import trajectory_error
from icub_drake.learning.mirror import mirror_points
from icub_drake.learning.model_io import load_tp_gmms
from icub_drake.learning.task_frames import task_frames
from icub_drake.learning.tp_gmm import TaskParameterizedGMM
from icub_drake.perception.evaluation import reproduce
from icub_drake.tasks import TASKS


def record_pairs(task: str, n: int, seed: int, right: Recorder, left: Recorder, table_z: float):
    """n plans recorded by both arms: (X_right, X_left, poses_left, deviation (n,) m), the left's in its frame."""
    rng = np.random.default_rng(seed)
    X_r, X_l, poses_l, deviation = [], [], [], []
    while len(X_r) < n:
        try:
            plan = Teacher(table_z).plan(sample_dirt(rng, task), rng)
            a, b = right.record(plan), left.record(plan)
        except (ValueError, RecordingError):
            continue  # as the data set does: a plan the robot cannot execute is drawn again
        b.p_face = mirror_points(b.p_face)  # into the left arm's own frame
        xa, _ = postprocess(a, table_z)
        xb, pb = postprocess(b, table_z)
        X_r.append(xa)
        X_l.append(xb)
        poses_l.append(pb)
        deviation.append(float(np.linalg.norm(a.p_face - b.p_face, axis=1).max()))
    return np.array(X_r), np.array(X_l), np.array(poses_l), np.array(deviation)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--demos", type=int, default=100, help="plans per task (default 100)")
    parser.add_argument("--fit", type=int, default=70, help="of them fitted, the rest the test set (default 70)")
    parser.add_argument("--seed", type=int, default=7000, help="seed of the dirt and the teacher (default 7000)")
    parser.add_argument("--out", type=Path, default=Path("benchmarks/left_arm_demos.md"))
    args = parser.parse_args(argv)
    if not 0 < args.fit < args.demos:
        parser.error(f"--fit {args.fit}: expected between 1 and --demos - 1 ({args.demos - 1})")
    start = time.time()
    table_z = load_scenario().table.xyz[2]
    right, left = Recorder(load_scenario()), Recorder(load_scenario("both_arms"), side="left")
    shipped, frame_z = load_tp_gmms(DEFAULT_TPGMM)
    lines = [
        "# Mirrored right-arm demonstrations against recorded left-arm ones",
        "",
        f"`.venv/bin/python benchmarks/left_arm_demos.py --demos {args.demos} --fit {args.fit} --seed {args.seed}` "
        f"({platform.machine()}, {os.cpu_count()} cores; {{elapsed}} s). Test set: the {args.demos - args.fit} last "
        "left-recorded demonstrations of each task, in the left arm's frame; each model reproduces them from "
        "their true frames.",
        "",
        "| task | right vs left recording, largest gap (mean over demos) | TP-GMM fitted on | trajectory AME |",
        "|---|---|---|---|",
    ]
    for k, task in enumerate(TASKS):
        X_r, X_l, poses, gap = record_pairs(task, args.demos, args.seed + k, right, left, table_z)
        A, b = task_frames(poses, z=table_z)
        fit, test = slice(0, args.fit), slice(args.fit, None)
        models = {
            f"{args.fit} mirrored right-arm demos": TaskParameterizedGMM(n_components=5).fit(X_r[fit], A[fit], b[fit]),
            f"{args.fit} left-arm demos": TaskParameterizedGMM(n_components=5).fit(X_l[fit], A[fit], b[fit]),
        }
        labels = np.full(len(poses[test]), k)  # the task's index in TASKS
        rows = {name: reproduce({task: m}, table_z, labels, poses[test], X_l.shape[1]) for name, m in models.items()}
        rows["the shipped TP-GMMs (right-arm data set)"] = reproduce(shipped, frame_z, labels, poses[test], X_l.shape[1])
        for i, (name, gen) in enumerate(rows.items()):
            ame = float(trajectory_error(gen, X_l[test][..., 1:]).mean())
            first = f"{1e3 * gap.max():.4f} mm ({1e3 * gap.mean():.4f} mm)" if i == 0 else ""
            lines.append(f"| {task if i == 0 else ''} | {first} | {name} | {100 * ame:.3f} cm |")
    text = "\n".join(lines).replace("{elapsed}", f"{time.time() - start:.0f}") + "\n"
    write_atomic(args.out, text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

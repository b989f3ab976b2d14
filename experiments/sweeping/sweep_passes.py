"""A whole sweep episode seen from above, pass by pass: the lentils before each pass, those left on the
table after it, the pass's planned path and frames — where the lentils that never reach the bin end up.

    .venv/bin/python experiments/sweeping/sweep_passes.py --seed 5003 --frames truth --out /tmp/sweep_5003.png

The sweep dirt `sample_dirt(default_rng(seed), "sweep")` (as `icub-drake simulate --task sweep --seed S`)
or the dirt spec `--dirt FILE`, the shipped TP-GMMs, `--frames` truth (the teacher's) or cnn (the shipped estimator), `--passes` passes
(default 3), in `--scenario` (default: the default one). Prints, per pass, the fraction in the bin and the lentils left on the table (x, y, and whether
the pass moved them) and those knocked off it. ~30 s a pass.
"""

from __future__ import annotations

import argparse
import warnings
from pathlib import Path

import numpy as np


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--frames", choices=("truth", "cnn"), default="truth")
    ap.add_argument("--passes", type=int, default=3)
    ap.add_argument("--scenario", default="default", help="a scenario name or YAML path")
    ap.add_argument("--dirt", default=None, help="a dirt spec file instead of the seed's sampled dirt")
    ap.add_argument("--out", required=True, help="PNG to write")
    args = ap.parse_args(argv)
    warnings.filterwarnings("ignore")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from icub_drake.demonstrations.teacher import TABLE_EDGE_X
    from icub_drake.episode import lentil_fractions, lentil_places, run_pass
    from icub_drake.io import write_atomic
    from sweep_diagnosis import sweep_episode  # the script's directory is first on sys.path

    episode, simulator, context, scenario, lentils = sweep_episode(args.seed, args.frames, scenario=args.scenario, dirt=args.dirt)

    def on_table(p):
        return lentil_places(p, scenario)[1]

    def in_bin_mask(p):
        return lentil_places(p, scenario)[0]

    fig, axes = plt.subplots(1, args.passes, figsize=(5.0 * args.passes, 3.4), squeeze=False)
    before = lentils()
    for k, ax in enumerate(axes[0]):
        metrics = run_pass(episode, simulator, k)
        after = lentils()
        path = episode.diagram.GetOutputPort("trajectory_source.planned_path").Eval(context).reshape(-1, 3)
        frames = np.array(metrics["frames_predicted"])
        in_bin, off_table = lentil_fractions(episode, context)
        was, left = on_table(before), on_table(after)
        moved = np.linalg.norm(after[:, :2] - before[:, :2], axis=1) >= 0.005
        print(f"pass {k + 1}: {metrics['task_predicted']}, frames {np.round(frames[:, :2], 3).tolist()}, "
              f"{in_bin:.0%} in the bin, {off_table:.0%} off the table elsewhere, {left.sum()} left on the table")
        for i in np.flatnonzero(left):
            print(f"    lentil {i:2d} at ({after[i, 0]:+.3f}, {after[i, 1]:+.3f}){'  moved' if moved[i] else ''}")
        for i in np.flatnonzero(was & ~left & ~in_bin_mask(after)):
            print(f"    lentil {i:2d} off the table, at ({after[i, 0]:+.3f}, {after[i, 1]:+.3f}, {after[i, 2]:+.3f})")
        ax.axhline(TABLE_EDGE_X, color="k", lw=1)
        ax.scatter(before[was, 1], before[was, 0], s=10, c="tab:orange", label="before the pass")
        ax.scatter(after[left, 1], after[left, 0], s=14, c="tab:brown", marker="x", label="left after it")
        if not metrics["skipped"]:
            ax.plot(path[:, 1], path[:, 0], "b--", lw=1, label="planned path")
            ax.scatter(frames[:, 1], frames[:, 0], c=["r", "g", "b"], s=30, zorder=5, label="frames")
        ax.set_aspect("equal")
        ax.set_xlim(-0.02, 0.42)
        ax.set_ylim(-0.31, -0.12)
        ax.set_xlabel("y (m)")
        ax.set_title(f"pass {k + 1}: {in_bin:.0%} in the bin", fontsize=9)
        before = after
    axes[0][0].set_ylabel("x (m), towards the robot")
    axes[0][0].legend(fontsize=6, loc="lower left")
    what = Path(args.dirt).stem if args.dirt else f"seed {args.seed}"
    fig.suptitle(f"sweep {what}, {args.frames} frames", fontsize=10)
    fig.tight_layout()
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    write_atomic(args.out, buf.getvalue())
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

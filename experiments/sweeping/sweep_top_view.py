"""A sweep's first pass seen from above: the lentils before and after, the planned path, the sponge face's
centre in contact and its outline along the way — where the lentils go, and which side of the sponge
pushes them.

    .venv/bin/python experiments/sweeping/sweep_top_view.py --seed 0 --out docs/figures/sweep_top_view_seed0.png [--tpgmm teacher]

The sweep dirt `sample_dirt(default_rng(seed), "sweep")`, the teacher's frames, one pass
(`sweep_diagnosis.first_pass`).
`--tpgmm teacher` fits the TP-GMMs on 80 teacher plans per task (`truth_frames.teacher_tp_gmms`, seed 0;
seconds, and follows the teacher as the code has it) instead of loading the shipped ones.
"""

from __future__ import annotations

import argparse
import warnings

import numpy as np


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--tpgmm", default=None, help="'teacher', or a TP-GMM npz (default: the shipped ones)")
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    warnings.filterwarnings("ignore")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from icub_drake.config import load_scenario
    from icub_drake.demonstrations.teacher import SPONGE_HALF, TABLE_EDGE_X
    from icub_drake.io import write_atomic
    from icub_drake.station import sponge_face_frame
    from icub_drake.truth_frames import teacher_tp_gmms
    from sweep_diagnosis import first_pass  # the script's directory is first on sys.path

    z = load_scenario("default").table.xyz[2]
    tpgmm = teacher_tp_gmms(80, z, seed=0) if args.tpgmm == "teacher" else args.tpgmm
    track = []

    def watch(episode, context):
        plant, face = episode.station.plant, sponge_face_frame(episode.station)

        def on_sample(t):
            X = face.CalcPoseInWorld(plant.GetMyContextFromRoot(context))
            track.append((X.translation(), X.rotation().matrix()))

        return on_sample

    r = first_pass(args.seed, tpgmm, watch)
    episode, context, metrics, before, after = r["episode"], r["context"], r["metrics"], r["before"], r["after"]
    path = episode.diagram.GetOutputPort("trajectory_source.planned_path").Eval(context).reshape(-1, 3)
    frames = np.array(metrics["frames_predicted"])
    fig, ax = plt.subplots(figsize=(7, 4.6))
    ax.axhline(TABLE_EDGE_X, color="k", lw=1)
    ax.text(-0.045, TABLE_EDGE_X + 0.003, "table's edge (the bin beyond)", fontsize=8)
    ax.scatter(before[:, 1], before[:, 0], s=10, c="tab:orange", label="lentils before")
    on = r["on_table"]
    ax.scatter(after[on, 1], after[on, 0], s=14, c="tab:brown", marker="x", label="left on the table after")
    ax.plot(path[:, 1], path[:, 0], "b--", lw=1, label="planned path")
    contact = [(p, R) for p, R in track if p[2] < z + 0.004]
    if contact:
        ax.plot([p[1] for p, _ in contact], [p[0] for p, _ in contact], "g-", lw=1, label="face centre in contact")
        for p, R in contact[:: max(1, len(contact) // 8)] + [contact[-1]]:
            ex, ey = R[:2, 0], R[:2, 1]
            corners = np.array([p[:2] + sx * SPONGE_HALF[0] * ex + sy * SPONGE_HALF[1] * ey
                                for sx, sy in ((1, 1), (1, -1), (-1, -1), (-1, 1), (1, 1))])
            ax.plot(corners[:, 1], corners[:, 0], "g-", lw=0.5, alpha=0.6)
    ax.scatter(frames[:, 1], frames[:, 0], c=["r", "g", "b"], s=40, zorder=5, label="frames: initial, middle, final")
    ax.set_xlabel("y (m), to the robot's right")
    ax.set_ylabel("x (m), towards the robot")
    ax.set_aspect("equal")
    ax.set_xlim(-0.05, 0.32)
    ax.set_ylim(-0.30, -0.10)
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title(f"sweep seed {args.seed}, first pass, teacher's frames: {metrics['lentils_in_bin_fraction']:.0%} in the bin", fontsize=9)
    fig.tight_layout()
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    write_atomic(args.out, buf.getvalue())
    print(f"seed {args.seed}: {metrics['lentils_in_bin_fraction']:.1%} in the bin; wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

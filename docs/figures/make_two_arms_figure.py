"""Both arms on the whole table: where each reaches, what the eye sees, and what each arm's network reads.

    .venv/bin/python docs/figures/make_two_arms_figure.py [--seed 5] [--out docs/figures/two_arms.png]

Left: the table seen from above (root frame; the robot at the bottom, its right to the right), with each
arm's flat-sponge reach on the table (`reach.reachable`, right in orange, left in blue), the dirt's
workspaces (`dirt.whole_table.SIDE_WORKSPACES`: right, left and the middle strip; `WHOLE_TABLE` dashed)
and the bin's inside. Right, top: the right eye of the both-arm station (models/scenarios/both_arms.yaml)
over a both-sided sweep table drawn from `seed`; below it the two arms' views the shipped network reads
(`CanonicalView.of(scenario, side=...)`: the right half, and the left half mirrored, in the default head's
view), each with the network's frames (red initial, green intermediate, blue final).
"""

from __future__ import annotations

import argparse
import io

import numpy as np


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=5, help="seed of the both-sided sweep table (default: 5)")
    parser.add_argument("--out", default="docs/figures/two_arms.png", help="the picture (default: docs/figures/two_arms.png)")
    args = parser.parse_args(argv)
    import cv2
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    from icub_drake import reach
    from icub_drake.config import DEFAULT_CHECKPOINT, load_scenario
    from icub_drake.demonstrations.overlay import draw_overlay
    from icub_drake.dirt.whole_table import SIDE_WORKSPACES, WHOLE_TABLE, sample_whole_table
    from icub_drake.eye_view import EyeView
    from icub_drake.io import write_png
    from icub_drake.perception.canonical_view import CanonicalView
    from icub_drake.perception.estimator import load_estimator
    from icub_drake.station import bin_inside

    both, default = load_scenario("both_arms"), load_scenario("default")
    z = both.table.xyz[2]
    fig, ax = plt.subplots(figsize=(4.6, 4.8), dpi=110)
    xs, ys = np.linspace(-0.33, -0.12, 211), np.linspace(-0.33, 0.33, 331)
    X, Y = np.meshgrid(xs, ys)
    points = np.column_stack([X.ravel(), Y.ravel(), np.full(X.size, z)])
    for side, colour in (("right", "tab:orange"), ("left", "tab:blue")):
        inside = reach.reachable(points, z, side).reshape(X.shape)
        # The table drawn as the robot sees it from behind: its y (right) across, its x (forward: −x) up.
        ax.contourf(Y, -X, inside.astype(float), levels=[0.5, 1.5], colors=[colour], alpha=0.3)
        ax.contour(Y, -X, inside.astype(float), levels=[0.5], colors=[colour], linewidths=1.0)
        ax.plot([], [], color=colour, lw=6, alpha=0.4, label=f"{side} arm's flat-sponge reach")
    for name, w in SIDE_WORKSPACES.items():
        ax.add_patch(Rectangle((w.y[0], -w.x[1]), w.y[1] - w.y[0], w.x[1] - w.x[0], fill=False, lw=1.0,
                               ec={"right": "tab:orange", "left": "tab:blue", "middle": "k"}[name]))
    ax.add_patch(Rectangle((WHOLE_TABLE.y[0], -WHOLE_TABLE.x[1]), WHOLE_TABLE.y[1] - WHOLE_TABLE.y[0],
                           WHOLE_TABLE.x[1] - WHOLE_TABLE.x[0], fill=False, lw=1.5, ls="--", ec="k", label="dirt workspace"))
    (bx0, bx1), (by0, by1) = bin_inside(both)
    ax.add_patch(Rectangle((by0, -bx1), by1 - by0, bx1 - bx0, fc="0.4", alpha=0.5, label="bin's inside"))
    ax.axhline(-both.table.xyz[0], color="0.3", lw=0.8)
    ax.text(0.0, 0.148, "table's front edge", ha="center", va="top", fontsize=7)
    ax.set(xlabel="y (m): the robot's right →", ylabel="−x (m): in front of the robot ↑", aspect="equal",
           xlim=(-0.34, 0.34), ylim=(0.08, 0.34))
    ax.legend(loc="upper center", fontsize=7, ncol=2, frameon=False, bbox_to_anchor=(0.5, 1.18))
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    top = cv2.cvtColor(cv2.imdecode(np.frombuffer(buf.getvalue(), np.uint8), cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)

    spec = sample_whole_table(np.random.default_rng(args.seed), "sweep", "both")
    image = EyeView(both).render(spec)
    network = load_estimator(DEFAULT_CHECKPOINT)
    tiles = [_label(cv2.resize(image, None, fx=2, fy=2, interpolation=cv2.INTER_LINEAR), "the right eye, both arms' station")]
    for side in ("right", "left"):
        view = CanonicalView.of(both, side=side)(image)
        _, frames = network.read(view)
        shown = draw_overlay(view, frames, np.zeros((0, 2)), default)
        caption = "right arm's view" if side == "right" else "left arm's view (mirrored)"
        tiles.append(_label(cv2.resize(shown, None, fx=1, fy=1, interpolation=cv2.INTER_LINEAR), caption, 0.45))
    views = np.hstack(tiles[1:])
    panel = np.vstack([tiles[0], views])
    h = panel.shape[0]
    top = cv2.resize(top, (round(top.shape[1] * h / top.shape[0]), h), interpolation=cv2.INTER_AREA)
    write_png(args.out, np.hstack([top, panel]))
    print(f"wrote {args.out}")
    return 0


def _label(image, text, scale=0.55):
    import cv2

    out = np.ascontiguousarray(image.copy())
    cv2.putText(out, text, (6, 16), cv2.FONT_HERSHEY_SIMPLEX, scale, (20, 20, 20), 1, cv2.LINE_AA)
    return out


if __name__ == "__main__":
    raise SystemExit(main())

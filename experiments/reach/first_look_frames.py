"""How far apart two checkpoints' frames are on the first look of campaign seeds (fresh tables).

    .venv/bin/python experiments/reach/first_look_frames.py --task sweep --seeds 0-49 --ckpt A --ckpt B

Renders the dirt of each seed (`sample_dirt`, as an episode's first look) with `EyeView` — the data
set's renderer, not the episode's camera, so a stand-in for the real first look — and prints, per seed,
the two checkpoints' tasks and the mean position distance of their three frames, and whether either
one's GMR path (shipped TP-GMMs) reaches the corner `clip_to_reach` cuts beyond the REACH rectangle.
"""

from __future__ import annotations

import argparse

import numpy as np

from reach_corner import rectangle_only  # the script's directory is first on sys.path
from icub_drake.campaign.seeds import parse_seeds


def main(argv=None) -> int:
    from icub_drake.dirt.sampling import sample_dirt
    from icub_drake.eye_view import EyeView
    from icub_drake.learning.metrics import frame_errors
    from icub_drake.learning.postprocess import phase_time
    from icub_drake.learning.task_frames import task_frames
    from icub_drake.perception.estimator import load_estimator
    from icub_drake.simulate import load_models
    from icub_drake.systems.tp_gmr_trajectory_source import N_PATH, clip_to_reach

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", choices=("wipe", "sweep"), default="sweep")
    ap.add_argument("--seeds", type=parse_seeds, default="0-49")
    ap.add_argument("--ckpt", action="append", required=True, help="two checkpoints")
    args = ap.parse_args(argv)
    if len(args.ckpt) != 2:
        raise SystemExit(f"--ckpt: expected two checkpoints, got {len(args.ckpt)}")
    nets = [load_estimator(c, num_threads=1) for c in args.ckpt]
    models, t, view, z = load_models(), phase_time(N_PATH), EyeView(), -0.03

    def cut(task, frames):
        """Whether the corner cut moves these frames or their (rectangle-clipped) GMR path."""
        frames = rectangle_only(frames)[0]
        A, b = task_frames(frames[None], z=z)
        path = rectangle_only(models[task].reproduce(t, A[0], b[0], method="product-then-gmr")[0])[0]
        return clip_to_reach(frames)[1] or clip_to_reach(path)[1]

    print("| seed | tasks | frames apart, mean (cm) | path in the cut corner |")
    print("|---|---|---|---|")
    apart = []
    for seed in args.seeds:
        image = view.render(sample_dirt(np.random.default_rng(seed), args.task))
        (ta, fa), (tb, fb) = (net(image) for net in nets)
        apart.append(100 * frame_errors(fa, fb)[0].mean())
        print(f"| {seed} | {ta} / {tb} | {apart[-1]:.1f} | {cut(ta, fa)} / {cut(tb, fb)} |")
    print(f"\n{len(apart)} seeds: frames {min(apart):.1f}–{max(apart):.1f} cm apart, mean {np.mean(apart):.2f} cm.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

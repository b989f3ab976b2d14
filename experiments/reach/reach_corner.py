"""One pass with the frames a checkpoint reads from a look, tracked with the REACH rectangle alone and
with its far right corner cut (`systems.tp_gmr_trajectory_source.clip_to_reach`).

    icub-drake simulate --task wipe --seed 33 --frames cnn --no-video --no-replay --out runs/w33
    .venv/bin/python experiments/reach/reach_corner.py --look runs/w33/look_2.png --task wipe --seed 33

Runs pass 1 of the episode of `--seed` (its dirt, default scenario, shipped TP-GMMs) with the frames
`--ckpt` reads from `--look`, twice: clipping frames and path to the rectangle only (the rule before
commit 07b7f3f) and to the shipped rule. Prints the contact tracking RMS of each, per axis, and the
worst sample.
"""

from __future__ import annotations

import argparse
import warnings

import numpy as np


def rectangle_only(points, reach=None):
    """The clip before the corner cut: x, y into the REACH rectangle."""
    from icub_drake.systems.tp_gmr_trajectory_source import REACH

    reach = reach or REACH
    p = np.array(points, dtype=float)
    c = p.copy()
    c[:, 0] = np.clip(p[:, 0], *reach.x)
    c[:, 1] = np.clip(p[:, 1], *reach.y)
    return c, bool(np.any(np.abs(c - p) > 1e-12))


def track(task: str, frames: np.ndarray, seed: int) -> np.ndarray:
    """Contact samples' errors (n, 3) in m, face centre − set-point, over one pass with fixed frames."""
    from pydrake.systems.analysis import Simulator

    from icub_drake.config import load_scenario
    from icub_drake.dirt.sampling import sample_dirt
    from icub_drake.episode import build_episode, run_pass, watch_for_divergence
    from icub_drake.simulate import load_models
    from icub_drake.station import sponge_face_frame

    scenario = load_scenario("default")
    episode = build_episode(scenario, sample_dirt(np.random.default_rng(seed), task), lambda rgb: (task, frames),
                            load_models(), uses_dirt=False)
    simulator = Simulator(episode.diagram, episode.context)
    watch_for_divergence(episode, simulator)
    context = simulator.get_mutable_context()
    simulator.Initialize()
    plant, face = episode.station.plant, sponge_face_frame(episode.station)
    plant_context = plant.GetMyContextFromRoot(context)
    errors = []

    def on_sample(t):
        if episode.source.plan(episode.source.GetMyContextFromRoot(context)).in_contact(t):
            desired = episode.diagram.GetOutputPort("trajectory_source.X_WE_desired").Eval(context).translation()
            errors.append(face.CalcPoseInWorld(plant_context).translation() - desired)

    run_pass(episode, simulator, 0, on_sample=on_sample)
    return np.array(errors)


def main(argv=None) -> int:
    import cv2

    import icub_drake.systems.tp_gmr_trajectory_source as trajectory_source
    from icub_drake.perception.estimator import load_estimator
    from icub_drake.simulate import DEFAULT_CHECKPOINT

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--look", required=True, help="a look image (look_<k>.png of a run folder)")
    ap.add_argument("--task", choices=("wipe", "sweep"), required=True)
    ap.add_argument("--seed", type=int, required=True, help="the episode whose dirt is on the table")
    ap.add_argument("--ckpt", default=str(DEFAULT_CHECKPOINT))
    args = ap.parse_args(argv)
    bgr = cv2.imread(args.look, cv2.IMREAD_COLOR)
    if bgr is None:
        raise SystemExit(f"--look: {args.look} is missing or not an image")
    task, frames = load_estimator(args.ckpt, num_threads=1)(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB))
    if task != args.task:
        raise SystemExit(f"--look: the checkpoint reads {task!r}, expected --task {args.task!r}")
    warnings.simplefilter("ignore")
    print(f"frames read: {np.round(frames, 3).tolist()}\n")
    print("| clip | tracking RMS (mm) | x / y / z RMS (mm) | worst sample (mm) |")
    print("|---|---|---|---|")
    shipped = trajectory_source.clip_to_reach
    for name, rule in (("rectangle only", rectangle_only), ("corner cut (shipped)", shipped)):
        trajectory_source.clip_to_reach = rule
        try:
            e = 1e3 * track(task, frames, args.seed)
        finally:
            trajectory_source.clip_to_reach = shipped
        print(f"| {name} | {np.sqrt((e ** 2).sum(1).mean()):.1f} | "
              f"{' / '.join(f'{v:.1f}' for v in np.sqrt((e ** 2).mean(0)))} | {np.linalg.norm(e, axis=1).max():.1f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

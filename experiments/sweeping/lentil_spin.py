"""One lentil of a sweep episode followed step by step: its position, speed and spin, with the sponge
face's position — how a diverging sweep episode came to "the plant state is not finite".

    .venv/bin/python experiments/sweeping/lentil_spin.py --seed 1 --from 4.0 --to 8.2 --lentil 31 [--frames cnn]

The sweep dirt of `--seed`, the shipped models, every 2 ms from `--from` to `--to` s; prints a line per
step whose spin exceeds `--min-spin` rad/s (and every 100th), and which state entries are not finite when
the monitor stops the run. The divergence it was written for (seed 1, lentil 31, with the disc's 100x
inertia of commit 969a885 and that commit's network) is gone with the isotropic inertia; on the current
code the same command shows the lentil's spin staying bounded.
"""

from __future__ import annotations

import argparse
import warnings

import numpy as np


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--from", dest="t0", type=float, default=4.0)
    ap.add_argument("--to", dest="t1", type=float, default=8.2)
    ap.add_argument("--lentil", type=int, default=0)
    ap.add_argument("--frames", choices=("cnn", "truth"), default="cnn")
    ap.add_argument("--min-spin", type=float, default=100.0)
    args = ap.parse_args(argv)
    warnings.filterwarnings("ignore")
    from pydrake.systems.analysis import Simulator

    from icub_drake.config import load_scenario
    from icub_drake.dirt.sampling import sample_dirt
    from icub_drake.episode import build_episode, watch_for_divergence
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import load_models
    from icub_drake.station import sponge_face_frame

    scenario = load_scenario("default")
    spec = sample_dirt(np.random.default_rng(args.seed), "sweep")
    estimator, uses_dirt = make_estimator(args.frames, "sweep", scenario, args.seed)
    episode = build_episode(scenario, spec, estimator, load_models(), uses_dirt=uses_dirt)
    simulator = Simulator(episode.diagram, episode.context)
    watch_for_divergence(episode, simulator)
    simulator.Initialize()
    plant, context = episode.station.plant, simulator.get_mutable_context()
    simulator.AdvanceTo(args.t0)
    body, face = episode.station.lentils[args.lentil], sponge_face_frame(episode.station)
    t, k, peak = context.get_time(), 0, 0.0
    while t < args.t1:
        t += 0.002
        k += 1
        try:
            simulator.AdvanceTo(t)
        except RuntimeError as exc:
            x = plant.GetPositionsAndVelocities(plant.GetMyContextFromRoot(context))
            print(f"stopped: {str(exc).splitlines()[0][:200]}; non-finite state entries {np.flatnonzero(~np.isfinite(x))[:10].tolist()} "
                  f"of {len(x)} ({plant.num_positions()} positions)")
            break
        pc = plant.GetMyContextFromRoot(context)
        v = body.EvalSpatialVelocityInWorld(pc)
        spin = float(np.linalg.norm(v.rotational()))
        peak = max(peak, spin)
        if spin > args.min_spin or k % 100 == 0:
            print(f"t {t:.3f} s  lentil {np.round(body.EvalPoseInWorld(pc).translation(), 4).tolist()}  "
                  f"speed {np.linalg.norm(v.translational()):.3f} m/s  spin {spin:.1f} rad/s  "
                  f"face {np.round(face.CalcPoseInWorld(pc).translation(), 4).tolist()}")
    print(f"peak spin of lentil {args.lentil}: {peak:.1f} rad/s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

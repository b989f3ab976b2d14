"""Where the lentils go in a sweep's first pass, and what the sponge did: the measurement behind the README's
account of why sweeping falls short.

    .venv/bin/python experiments/sweeping/sweep_diagnosis.py --seeds 0,1,2

For each seed: the sweep dirt `sample_dirt(default_rng(seed), "sweep")`, the teacher's frames (`truth`),
the shipped TP-GMMs, one pass. Reports, per seed, the lentils that fell in the bin, those the sponge never
moved (< 5 mm: it landed on them), those pushed but left on the table and how far they moved sideways
(+y), and the sponge in contact: its yaw at the first and last contact sample (0 = palm down, fingers
forward; the long 13 cm side is across the stroke at 0) and the farthest x its face centre reached
(the table edge is at x = −0.15; the plan goes to −0.175). Writes ``experiments/sweeping/sweep_diagnosis.md``.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import warnings

import numpy as np

from icub_drake.campaign.seeds import parse_seeds


def sweep_episode(seed: int, frames: str = "truth", tpgmm=None, scenario: str = "default", dirt=None):
    """The initialised sweep episode of `seed` (its sampled dirt, or the dirt spec file `dirt`; `frames`
    "truth" or "cnn", the TP-GMMs `tpgmm` as in `first_pass`, `scenario` a name or a YAML path): (episode, simulator, its context, the
    scenario, lentils() → the lentil positions (n, 3) now). A pass whose physics blows up raises
    RuntimeError (`episode.watch_for_divergence`)."""
    from pydrake.systems.analysis import Simulator

    from icub_drake.config import load_scenario
    from icub_drake.dirt.sampling import sample_dirt
    from icub_drake.dirt.spec import load_dirt_spec
    from icub_drake.episode import build_episode, watch_for_divergence
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import load_models

    scenario = load_scenario(scenario)
    estimator, uses_dirt = make_estimator(frames, "sweep", scenario, seed)
    models = tpgmm if isinstance(tpgmm, dict) else (load_models() if tpgmm is None else load_models(tpgmm))
    spec = sample_dirt(np.random.default_rng(seed), "sweep") if dirt is None else load_dirt_spec(dirt)
    episode = build_episode(scenario, spec, estimator, models, uses_dirt=uses_dirt)
    simulator = Simulator(episode.diagram, episode.context)
    watch_for_divergence(episode, simulator)
    context = simulator.get_mutable_context()
    simulator.Initialize()

    def lentils():
        poses = episode.diagram.GetOutputPort("plant.body_poses").Eval(context)
        return np.array([poses[int(b.index())].translation() for b in episode.station.lentils])

    return episode, simulator, context, scenario, lentils


def first_pass(seed: int, tpgmm=None, watch=None, scenario: str = "default") -> dict:
    """One pass of the sweep dirt of `seed` with the teacher's frames and the TP-GMMs `tpgmm` (default: the
    shipped ones; a path, or the models themselves as {"wipe": ..., "sweep": ...}), in `scenario` (a name
    or a YAML path). Returns the episode, its context, the scenario, the lentil positions (n, 3) before
    and after, `on_table` (n,) bool and the pass's `metrics` (`run_pass`). `watch(episode, context)`, if
    given, returns the `on_sample(t)` that `run_pass` calls as the pass runs. A pass whose physics blows
    up raises RuntimeError (`episode.watch_for_divergence`) instead of aborting the process."""
    from icub_drake.episode import run_pass

    episode, simulator, context, scenario, lentils = sweep_episode(seed, "truth", tpgmm, scenario)
    before = lentils()
    metrics = run_pass(episode, simulator, 0, on_sample=watch(episode, context) if watch else None)
    after = lentils()
    on_table = (after[:, 2] > scenario.table.xyz[2] - 0.005) & (after[:, 0] < scenario.table.xyz[0])
    return {"episode": episode, "context": context, "scenario": scenario, "before": before, "after": after,
            "on_table": on_table, "metrics": metrics}


def diagnose(seed: int) -> dict:
    from icub_drake.episode import lentil_fractions
    from icub_drake.station import sponge_face_frame

    track = []

    def watch(episode, context):
        plant, face = episode.station.plant, sponge_face_frame(episode.station)

        def on_sample(t):
            X = face.CalcPoseInWorld(plant.GetMyContextFromRoot(context))
            R = X.rotation().matrix()
            # Yaw past palm-down-fingers-forward (PALM_DOWN's x axis is −x of the world).
            track.append((*X.translation(), np.degrees(np.arctan2(-R[1, 0], -R[0, 0]))))

        return on_sample

    r = first_pass(seed, watch=watch)
    before, after = r["before"], r["after"]
    in_bin, off_table = lentil_fractions(r["episode"], r["context"])
    track = np.array(track)
    contact = track[track[:, 2] < r["scenario"].table.xyz[2] + 0.004]
    moved = np.linalg.norm(after[:, :2] - before[:, :2], axis=1)
    pushed_left = r["on_table"] & (moved >= 0.005)
    return {"seed": seed, "n": len(before), "in_bin": in_bin, "off_table": off_table,
            "untouched": float(np.mean(moved < 0.005)), "pushed_left": float(np.mean(pushed_left)),
            "pushed_left_dy_mm": float(1e3 * np.mean(after[pushed_left, 1] - before[pushed_left, 1])) if pushed_left.any() else 0.0,
            "yaw_first_deg": float(contact[0, 3]) if len(contact) else float("nan"),
            "yaw_last_deg": float(contact[-1, 3]) if len(contact) else float("nan"),
            "face_x_max": float(contact[:, 0].max()) if len(contact) else float("nan")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="0,1,2")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    rows = [diagnose(s) for s in parse_seeds(args.seeds)]
    lines = [f"`.venv/bin/python experiments/sweeping/sweep_diagnosis.py --seeds {args.seeds}` ({datetime.date.today()}, "
             f"{platform.machine()}, {os.cpu_count()} cores): first pass of a sweep, teacher's frames.", "",
             "| seed | lentils | in the bin | never moved (landed on) | pushed, left on the table | their mean sideways (+y) move | "
             "sponge yaw, first → last contact | face centre's farthest x |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['seed']} | {r['n']} | {r['in_bin']:.0%} | {r['untouched']:.0%} | {r['pushed_left']:.0%} | "
                     f"{r['pushed_left_dy_mm']:+.0f} mm | {r['yaw_first_deg']:.0f}° → {r['yaw_last_deg']:.0f}° | "
                     f"{r['face_x_max']:.3f} m |")
    text = "\n".join(lines) + "\n"
    print(text)
    from icub_drake.io import write_atomic

    write_atomic("experiments/sweeping/sweep_diagnosis.md", text)


if __name__ == "__main__":
    main()

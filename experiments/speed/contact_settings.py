"""What the contact settings cost an episode and what they change: one 3-pass wipe or sweep (the teacher's
frames, no video) per setting and seed, with its wall time, real-time factor and outcome.

    .venv/bin/python experiments/speed/contact_settings.py [--task wipe] [--seeds 7000,7001] [--settings ...]

A setting is TIME_STEP/APPROXIMATION (e.g. 0.002/lagged, the default's, or 0.004/similar). Prints Markdown.
"""

from __future__ import annotations

import argparse
import copy
import datetime
import os
import platform

import numpy as np

from icub_drake.campaign.seeds import parse_seeds


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", choices=("wipe", "sweep"), default="wipe")
    ap.add_argument("--seeds", default="7000,7001")
    ap.add_argument("--settings", default="0.002/lagged,0.004/lagged,0.002/similar,0.002/tamsi")
    args = ap.parse_args(argv)
    from icub_drake.config import load_scenario
    from icub_drake.dirt.sampling import sample_dirt
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import load_models, simulate_episode
    from icub_drake.tasks import CLEANED_KEY

    base, models = load_scenario(), load_models()
    settings = [(float(s.split("/")[0]), s.split("/")[1]) for s in args.settings.split(",")]
    print(f"`experiments/speed/contact_settings.py --task {args.task} --seeds {args.seeds} --settings {args.settings}` — "
          f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC, {platform.machine()}, {os.cpu_count()} cores, "
          f"load {os.getloadavg()[0]:.2f}\n")
    print("| seed | time step (s) | approximation | wall (s) | real-time factor | cleaned per pass | tracking RMS, max (mm) | peak force (N) |")
    print("|---|---|---|---|---|---|---|---|")
    for seed in parse_seeds(args.seeds):
        for dt, approx in settings:
            scenario = copy.deepcopy(base)
            scenario.contact.time_step, scenario.contact.discrete_contact_approximation = dt, approx
            estimator, uses_dirt = make_estimator("truth", args.task, scenario, seed)
            try:
                m = simulate_episode(scenario, sample_dirt(np.random.default_rng(seed), args.task), estimator, uses_dirt,
                                     models, passes=3, seed=seed, progress=False)
            except Exception as error:  # a setting that fails is a result here
                print(f"| {seed} | {dt:g} | {approx} | - | - | {type(error).__name__}: {str(error)[:80]} | - | - |", flush=True)
                continue
            if not m["passes"]:
                print(f"| {seed} | {dt:g} | {approx} | {m['wall_time_s']:.1f} | - | {m['status']}: "
                      f"{str(m.get('error', ''))[:80]} | - | - |", flush=True)
                continue
            ink = ", ".join(f"{p[CLEANED_KEY[args.task]]:.1%}" for p in m["passes"])
            print(f"| {seed} | {dt:g} | {approx} | {m['wall_time_s']:.1f} | {m['realtime_factor']:.2f}× | {ink} | "
                  f"{1000 * max(p['tracking_error_rms_m'] for p in m['passes']):.2f} | "
                  f"{max(p['max_contact_force_N'] for p in m['passes']):.1f} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Sweeps with the teacher's frames on a table raised by --dz, the torso leaned back as the scenario check
asks (`config.torso_pitch_for_table`) and upright (built directly: the check refuses it): per seed and
torso, each pass's tracking RMS, lentils in the bin and peak force. The right arm, the default station.

    .venv/bin/python experiments/reach/higher_table_sweeps.py [--dz 0.03] [--seeds 0,1]

Prints Markdown.
"""

from __future__ import annotations

import argparse
import copy

import numpy as np


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dz", type=float, default=0.03, help="table lift, m (default 0.03)")
    ap.add_argument("--seeds", default="0,1")
    args = ap.parse_args(argv)
    from icub_drake.appearance import moved
    from icub_drake.campaign.seeds import parse_seeds
    from icub_drake.config import load_scenario
    from icub_drake.dirt.sampling import sample_dirt
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import load_models, simulate_episode

    leaned = moved(load_scenario(), table_dz_m=args.dz)
    upright = copy.deepcopy(leaned)
    upright.fixed_joints_deg["torso_pitch"] = 0.0
    models = load_models()
    print(f"`experiments/reach/higher_table_sweeps.py --dz {args.dz:g} --seeds {args.seeds}`\n")
    print("| seed | torso pitch (°) | tracking RMS per pass (mm) | in the bin per pass | peak force (N) |")
    print("|---|---|---|---|---|")
    for seed in parse_seeds(args.seeds):
        for scenario in (upright, leaned):
            estimator, uses_dirt = make_estimator("truth", "sweep", scenario, seed)
            m = simulate_episode(scenario, sample_dirt(np.random.default_rng(seed), "sweep"), estimator, uses_dirt,
                                 models, passes=3, seed=seed, progress=False)
            passes = m["passes"]
            tracking = ", ".join(f"{1000 * p['tracking_error_rms_m']:.1f}" for p in passes)
            in_bin = ", ".join(f"{p['lentils_in_bin_fraction']:.1%}" for p in passes)
            force = max((p["max_contact_force_N"] for p in passes), default=0.0)
            print(f"| {seed} | {scenario.fixed_joints_deg['torso_pitch']:g} | {tracking} | {in_bin} | {force:.1f} |",
                  flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

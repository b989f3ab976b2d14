"""A wipe here against robosuite's `Wipe`, side by side: alternating episodes in one run, simulated seconds
per wall second for each and their ratio.

    .venv/bin/python benchmarks/bench_vs_robosuite.py --robosuite-python /tmp/rs/bin/python [--rounds 5]

Each round runs one of our 3-pass wipes (`simulate_episode`, the default scenario, the teacher's frames, no
video or replay: what `icub-drake simulate --task wipe --frames truth --no-video --no-replay` simulates),
then one robosuite Wipe episode of the same simulated duration (`robosuite_wipe_episode.py`, in the
Python given: robosuite is never a dependency of this project; its scripted policy keeps the tool
pressed and moving). Each side's wall time excludes its build (our diagram, `robosuite.make`). The
ratio is ours over robosuite's, per round and of the medians. The machine's load average is read
before each episode: run it on an otherwise idle machine, or say in `--note` what ran beside. Writes
benchmarks/vs_robosuite.md.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import statistics
import subprocess
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def ours(seed: int, scenario, models) -> dict:
    from icub_drake.dirt.sampling import sample_dirt
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import simulate_episode

    estimator, uses_dirt = make_estimator("truth", "wipe", scenario, seed)
    m = simulate_episode(scenario, sample_dirt(np.random.default_rng(seed), "wipe"), estimator, uses_dirt, models,
                         passes=3, seed=seed, progress=False)
    return {"simulated_s": m["sim_time_s"], "wall_s": m["wall_time_s"], "cleaned": m["final"]["ink_removed_fraction"]}


def theirs(python: str, seed: int, simulated_s: float) -> dict:
    steps = int(round(simulated_s * 20))  # robosuite's Wipe controls at 20 Hz
    out = subprocess.run([python, str(HERE / "robosuite_wipe_episode.py"), "--seed", str(seed), "--steps", str(steps)],
                         capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"robosuite episode failed ({python}): {out.stderr.strip().splitlines()[-1:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robosuite-python", required=True, help="a Python where robosuite (1.5.2) imports")
    ap.add_argument("--rounds", type=int, default=5, help="episodes of each (default 5)")
    ap.add_argument("--seed-start", type=int, default=7000)
    ap.add_argument("--note", default="nothing else ran", help="what ran beside, for the record")
    ap.add_argument("--out", default=str(HERE / "vs_robosuite.md"))
    args = ap.parse_args(argv)
    if args.rounds < 1:
        ap.error(f"--rounds {args.rounds}: expected at least 1")
    probe = subprocess.run([args.robosuite_python, "-c", "import robosuite"], capture_output=True, text=True)
    if probe.returncode != 0:
        ap.error(f"--robosuite-python {args.robosuite_python}: robosuite does not import there")
    from icub_drake.config import load_scenario
    from icub_drake.io import write_atomic
    from icub_drake.simulate import load_models

    scenario, models = load_scenario(), load_models()
    rows, mine, peer, ratios, versions = [], [], [], [], ""
    for k in range(args.rounds):
        seed = args.seed_start + k
        load_a = os.getloadavg()[0]
        a = ours(seed, scenario, models)
        load_b = os.getloadavg()[0]
        b = theirs(args.robosuite_python, seed, a["simulated_s"])
        versions = f"robosuite {b['robosuite']}, MuJoCo {b['mujoco']}"
        rtf_a, rtf_b = a["simulated_s"] / a["wall_s"], b["simulated_s"] / b["wall_s"]
        mine.append(rtf_a), peer.append(rtf_b), ratios.append(rtf_a / rtf_b)
        rows.append(f"| {seed} | {a['simulated_s']:.1f} | {a['wall_s']:.1f} | {rtf_a:.2f}× | {a['cleaned']:.1%} | {load_a:.2f} | "
                    f"{b['wall_s']:.1f} | {rtf_b:.2f}× | {b['markers_wiped']} of {b['markers']}"
                    f"{' (' + ', '.join(b['early_ends']) + ')' if b['early_ends'] else ''} | {load_b:.2f} | {rtf_a / rtf_b:.2f} |")
        print(rows[-1], flush=True)
    command = " ".join(["benchmarks/bench_vs_robosuite.py", *sys.argv[1:]]) if argv is None else "bench_vs_robosuite.main"
    text = "\n".join([
        "# A wipe here against robosuite's Wipe, side by side", "",
        f"`{command}` — {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC, {platform.machine()}, "
        f"{os.cpu_count()} cores, Python {platform.python_version()}, {versions}; beside it: {args.note}.", "",
        "Ours: a 3-pass wipe with the teacher's frames, no video or replay. robosuite: Wipe, Panda, OSC_POSE at 20 Hz, "
        "2 ms MuJoCo steps, no camera, the scripted figure-eight pressed 1 cm into the table, for as long as ours "
        "simulated (resets, if any, counted in its wall time). Real-time factor: simulated over wall seconds, "
        "builds excluded; load: the 1-minute load average before each episode.", "",
        "| seed | ours: simulated (s) | wall (s) | real-time factor | ink removed | load | robosuite: wall (s) | "
        "real-time factor | markers wiped | load | ratio |",
        "|---|---|---|---|---|---|---|---|---|---|---|", *rows, "",
        f"Median real-time factor: ours **{statistics.median(mine):.2f}×**, robosuite **{statistics.median(peer):.2f}×**; "
        f"ratio of the medians **{statistics.median(mine) / statistics.median(peer):.2f}**, per round a median "
        f"{statistics.median(ratios):.2f} ({min(ratios):.2f}–{max(ratios):.2f}).", ""])
    print(text)
    write_atomic(args.out, text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

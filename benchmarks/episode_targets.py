"""Issue 6's targets over many seeded episodes: cleaned fraction per pass, forces, tracking, speed.

    .venv/bin/python benchmarks/episode_targets.py --task wipe --frames truth --seeds 0:20 --workers 2

Each seed samples its dirt (``sample_dirt(default_rng(seed), task)``) and runs 3 passes without video or
replay. Writes ``benchmarks/targets_<task>_<frames>.csv`` (one row per episode) and ``.md`` (the summary:
medians and the fraction of episodes meeting each target). A campaign tool proper is issue 7's
``icub-drake evaluate``; this script is the measurement behind the README's table.
"""

from __future__ import annotations

import argparse
import csv
import datetime
import io
import multiprocessing as mp
import os
import platform
import warnings

import numpy as np

from icub_drake.io import write_atomic


def one(job):
    task, frames, seed = job
    warnings.simplefilter("ignore")
    from icub_drake.config import load_scenario
    from icub_drake.dirt.sampling import sample_dirt
    from icub_drake.simulate import load_models, make_estimator, simulate_episode

    try:
        scenario = load_scenario()
        estimator, uses_dirt = make_estimator(frames, task, scenario, seed)
        m = simulate_episode(scenario, sample_dirt(np.random.default_rng(seed), task), estimator, uses_dirt,
                             load_models(), passes=3, seed=seed, progress=False)
    except Exception as exc:  # a failed episode is a row, never dropped
        return {"seed": seed, "error": f"{type(exc).__name__}: {exc}"}
    key = "ink_removed_fraction" if task == "wipe" else "lentils_in_bin_fraction"
    p = m["passes"]
    return {"seed": seed, "error": "", "pass1": p[0][key], "pass2": p[1][key], "pass3": p[2][key],
            "off_table": p[2]["lentils_off_table_fraction"], "max_force_N": max(x["max_contact_force_N"] for x in p),
            "tracking_rms_mm": 1e3 * max(x["tracking_error_rms_m"] for x in p),
            "arm_table_contacts": sum(x["arm_table_contact_samples"] for x in p),
            "task_correct": all(t == task for t in m["task_predicted"]), "realtime_factor": m["realtime_factor"]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", choices=("wipe", "sweep"), required=True)
    parser.add_argument("--frames", choices=("truth", "cnn"), default="truth")
    parser.add_argument("--seeds", default="0:20", help="START:STOP")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    start, stop = (int(v) for v in args.seeds.split(":"))
    jobs = [(args.task, args.frames, s) for s in range(start, stop)]
    # One process per episode (maxtasksperchild=1) and results collected as they come: a worker that
    # dies (Drake aborts the process on some internal failures) costs its episode, not the campaign.
    rows = []
    with mp.get_context("spawn").Pool(args.workers, maxtasksperchild=1) as pool:
        pending = {job[2]: pool.apply_async(one, (job,)) for job in jobs}
        for seed, result in pending.items():
            try:
                rows.append(result.get(timeout=900))
            except Exception as exc:  # noqa: BLE001 - a lost worker or a timeout is recorded, not raised
                rows.append({"seed": seed, "error": f"{type(exc).__name__}: {exc}"})
    rows.sort(key=lambda r: r["seed"])
    stem = f"benchmarks/targets_{args.task}_{args.frames}"
    fields = sorted({k for r in rows for k in r}, key=lambda k: (k != "seed", k))
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=fields)
    writer.writeheader()
    writer.writerows(rows)
    write_atomic(stem + ".csv", buf.getvalue())
    ok = [r for r in rows if not r["error"]]
    col = lambda k: np.array([r[k] for r in ok], float)  # noqa: E731
    final_target, first_target = (0.95, 0.70) if args.task == "wipe" else (0.90, None)
    lines = [f"`.venv/bin/python benchmarks/episode_targets.py --task {args.task} --frames {args.frames} --seeds {args.seeds}` "
             f"({datetime.date.today()}, {platform.machine()}, {os.cpu_count()} cores, {args.workers} workers): "
             f"{len(ok)} of {len(rows)} episodes ran" + (f"; failed seeds: {[r['seed'] for r in rows if r['error']]}" if len(ok) < len(rows) else "") + ".",
             "", "| figure | median | min | max | target | episodes meeting it |", "|---|---|---|---|---|---|"]

    def row(name, values, target, better):
        meets = "" if target is None else f"{np.mean(better(values, target)):.0%}"
        lines.append(f"| {name} | {np.median(values):.3g} | {values.min():.3g} | {values.max():.3g} | "
                     f"{'' if target is None else target} | {meets} |")

    if ok:
        row("cleaned after pass 1", col("pass1"), first_target, np.greater_equal)
        row("cleaned after pass 2", col("pass2"), None, None)
        row("cleaned after pass 3", col("pass3"), final_target, np.greater_equal)
        if args.task == "sweep":
            row("lentils off the table elsewhere", col("off_table"), 0.05, np.less_equal)
        row("peak contact force (N)", col("max_force_N"), 20, np.less_equal)
        row("tracking RMS in contact, worst pass (mm)", col("tracking_rms_mm"), 5, np.less_equal)
        row("arm–table contact samples", col("arm_table_contacts"), 0, np.less_equal)
        row("real-time factor (2 episodes at once)", col("realtime_factor"), None, None)
    text = "\n".join(lines) + "\n"
    print(text)
    write_atomic(stem + ".md", text)


if __name__ == "__main__":
    main()

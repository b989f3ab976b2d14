"""Sweeps of hand-made layouts unlike the sampler's clusters (`tests/data/layouts/*.json`: a line along
y, one tight cluster, two clusters far apart, strays, a pile at the front, the corners), 3 passes each.

    .venv/bin/python benchmarks/sweep_layouts.py [--frames cnn|truth] [--ckpt CKPT] [--tpgmm NPZ] [--workers 2] [--out benchmarks/sweep_layouts.md]
        [--layout corners ...] [--copies N] [--jitter-mm 5]

Prints and writes a table: lentils in the bin after each pass, the task read at each look, peak force,
worst pass's tracking, status. The shipped estimator and TP-GMMs unless named; seed 1 for the truth
teacher's draws.

One episode of a layout is one draw: a network's reading, and with it the outcome, can move by tens of
points when the lentils move by millimetres. `--copies N` runs each layout N times, the first as
written, copy k with every lentil moved by up to ±`--jitter-mm` in x and y (uniform, seeded by k, kept
inside the workspace and apart: `dirt.sampling.jittered`), and adds a summary per layout.
"""

from __future__ import annotations

import argparse
import datetime
import json
import platform
import warnings
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

LAYOUTS = Path(__file__).resolve().parents[1] / "tests" / "data" / "layouts"


def run_layout(path: str, frames: str, ckpt: str | None = None, tpgmm: str | None = None, passes: int = 3,
               copy: int = 0, jitter: float = 0.005) -> dict:
    warnings.filterwarnings("ignore")
    import numpy as np

    from icub_drake.config import load_scenario
    from icub_drake.dirt.sampling import jittered
    from icub_drake.dirt.spec import load_dirt_spec
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import DEFAULT_CHECKPOINT, DEFAULT_TPGMM, load_models, simulate_episode

    scenario = load_scenario("default")
    spec = load_dirt_spec(path)
    if copy:
        spec = jittered(spec, np.random.default_rng(copy), jitter)
    estimator, uses_dirt = make_estimator(frames, "sweep", scenario, 1, checkpoint=ckpt or DEFAULT_CHECKPOINT)
    m = simulate_episode(scenario, spec, estimator, uses_dirt, load_models(tpgmm or DEFAULT_TPGMM), passes=passes,
                         seed=1, progress=False)
    return {"layout": Path(path).stem, "copy": copy, "lentils": len(spec.lentils), "status": m["status"],
            "in_bin": [p["lentils_in_bin_fraction"] for p in m["passes"]],
            "off_table": max((p["lentils_off_table_fraction"] for p in m["passes"]), default=None),
            "tasks": m["task_predicted"], "force_N": max((p["max_contact_force_N"] for p in m["passes"]), default=None),
            "tracking_mm": 1000 * max((p["tracking_error_rms_m"] for p in m["passes"]), default=0.0)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", choices=("cnn", "truth"), default="cnn")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--ckpt", default=None, help="estimator checkpoint (default: the shipped one)")
    ap.add_argument("--tpgmm", default=None, help="TP-GMM file (default: the shipped one)")
    ap.add_argument("--out", type=Path, default=None, help="markdown file to write (default: print only)")
    ap.add_argument("--layout", action="append", default=None, metavar="NAME",
                    help="run only this layout (repeatable; default: every file in tests/data/layouts)")
    ap.add_argument("--copies", type=int, default=1, help="episodes per layout: the layout, then jittered copies")
    ap.add_argument("--jitter-mm", type=float, default=5.0, help="how far a copy moves each lentil, at most (mm)")
    args = ap.parse_args(argv)
    known = sorted(p.stem for p in LAYOUTS.glob("*.json"))
    unknown = sorted(set(args.layout or ()) - set(known))
    if unknown:
        ap.error(f"--layout {', '.join(unknown)}: expected one of {', '.join(known)}")
    if args.copies < 1 or not 0 < args.jitter_mm <= 20:
        ap.error(f"--copies {args.copies} --jitter-mm {args.jitter_mm}: expected copies >= 1 and a jitter in (0, 20] mm")
    jobs = [(str(LAYOUTS / f"{name}.json"), k) for name in (args.layout or known) for k in range(args.copies)]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(run_layout, [p for p, _ in jobs], [args.frames] * len(jobs), [args.ckpt] * len(jobs),
                             [args.tpgmm] * len(jobs), [3] * len(jobs), [k for _, k in jobs],
                             [args.jitter_mm / 1000] * len(jobs)))
    models = "".join(f" --{k} {v}" for k, v in (("ckpt", args.ckpt), ("tpgmm", args.tpgmm)) if v)
    models += "".join(f" --layout {name}" for name in args.layout or ())
    if args.copies > 1:
        models += f" --copies {args.copies} --jitter-mm {args.jitter_mm:g}"
    lines = [f"`.venv/bin/python benchmarks/sweep_layouts.py --frames {args.frames}{models}` "
             f"({datetime.date.today()}, {platform.machine()}, {platform.platform()}): 3 passes per episode.", ""]
    if args.copies > 1:
        lines += ["| layout | episodes | in the bin after pass 3: mean, lowest | episodes ≥ 90 % |", "|---|---|---|---|"]
        for name in args.layout or known:
            last = [r["in_bin"][-1] if r["in_bin"] else 0.0 for r in rows if r["layout"] == name]
            lines.append(f"| {name} | {len(last)} | {100 * sum(last) / len(last):.0f} %, {100 * min(last):.0f} % | "
                         f"{sum(b >= 0.9 for b in last)} |")
        lines.append("")
    lines += ["| layout | copy | lentils | in the bin after pass 1 / 2 / 3 | off the table | tasks read | peak force | tracking | status |",
              "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        bins = " / ".join(f"{100 * b:.0f} %" for b in r["in_bin"]) or "—"
        off = "—" if r["off_table"] is None else f"{100 * r['off_table']:.0f} %"
        force = "—" if r["force_N"] is None else f"{r['force_N']:.1f} N"
        lines.append(f"| {r['layout']} | {r['copy']} | {r['lentils']} | {bins} | {off} | {', '.join(r['tasks'])} | {force} | "
                     f"{r['tracking_mm']:.1f} mm | {r['status'][:60]} |")
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out is not None:
        from icub_drake.io import write_atomic

        write_atomic(args.out, text)
    print(json.dumps(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

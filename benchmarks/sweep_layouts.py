"""Sweeps of hand-made layouts unlike the sampler's clusters (`tests/data/layouts/*.json`: a line along
y, one tight cluster, two clusters far apart, strays, a pile at the front, the corners), 3 passes each.

    .venv/bin/python benchmarks/sweep_layouts.py [--frames cnn|truth] [--ckpt CKPT] [--tpgmm NPZ] [--workers 2] [--out benchmarks/sweep_layouts.md]

Prints and writes a table: lentils in the bin after each pass, the task read at each look, peak force,
worst pass's tracking, status. The shipped estimator and TP-GMMs unless named; seed 1 for the truth
teacher's draws.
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


def run_layout(path: str, frames: str, ckpt: str | None = None, tpgmm: str | None = None, passes: int = 3) -> dict:
    warnings.filterwarnings("ignore")
    from icub_drake.config import load_scenario
    from icub_drake.dirt.spec import load_dirt_spec
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import DEFAULT_CHECKPOINT, DEFAULT_TPGMM, load_models, simulate_episode

    scenario = load_scenario("default")
    spec = load_dirt_spec(path)
    estimator, uses_dirt = make_estimator(frames, "sweep", scenario, 1, checkpoint=ckpt or DEFAULT_CHECKPOINT)
    m = simulate_episode(scenario, spec, estimator, uses_dirt, load_models(tpgmm or DEFAULT_TPGMM), passes=passes,
                         seed=1, progress=False)
    return {"layout": Path(path).stem, "lentils": len(spec.lentils), "status": m["status"],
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
    args = ap.parse_args(argv)
    paths = sorted(str(p) for p in LAYOUTS.glob("*.json"))
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(run_layout, paths, [args.frames] * len(paths), [args.ckpt] * len(paths),
                             [args.tpgmm] * len(paths)))
    models = "".join(f" --{k} {v}" for k, v in (("ckpt", args.ckpt), ("tpgmm", args.tpgmm)) if v)
    lines = [f"`.venv/bin/python benchmarks/sweep_layouts.py --frames {args.frames}{models}` "
             f"({datetime.date.today()}, {platform.machine()}, {platform.platform()}): 3 passes per layout.", "",
             "| layout | lentils | in the bin after pass 1 / 2 / 3 | off the table | tasks read | peak force | tracking | status |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        bins = " / ".join(f"{100 * b:.0f} %" for b in r["in_bin"]) or "—"
        off = "—" if r["off_table"] is None else f"{100 * r['off_table']:.0f} %"
        force = "—" if r["force_N"] is None else f"{r['force_N']:.1f} N"
        lines.append(f"| {r['layout']} | {r['lentils']} | {bins} | {off} | {', '.join(r['tasks'])} | {force} | "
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

"""Time to generate demonstrations with 1 and 2 worker processes; extrapolated to 1000.

    .venv/bin/python benchmarks/bench_demos.py [--count 40]

Writes benchmarks/demos_results.md (machine, date, command, numbers). Each run starts from an empty
folder, so the times include starting the workers and building their stations.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import shutil
import tempfile
import time
from pathlib import Path

from icub_drake.demonstrations.dataset import generate
from icub_drake.io import write_atomic


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--count", type=int, default=40)
    args = parser.parse_args()
    rows = []
    for workers in (1, 2):
        out = Path(tempfile.mkdtemp(prefix="bench_demos_"))
        try:
            start = time.perf_counter()
            result = generate(out / "ds", args.count, seed=123, workers=workers, progress=False)
            wall = time.perf_counter() - start
        finally:
            shutil.rmtree(out, ignore_errors=True)
        rows.append((workers, wall, result["attempts"]))
        print(f"{workers} worker(s): {args.count} demos in {wall:.1f} s")
    lines = [
        "# Demonstration generation benchmark",
        "",
        f"Command: `.venv/bin/python benchmarks/bench_demos.py --count {args.count}`  ",
        f"Date: {datetime.date.today().isoformat()}; machine: {platform.platform()}, {os.cpu_count()} CPUs; "
        f"Python {platform.python_version()}.",
        "",
        f"{args.count} demonstrations (seed 123) from an empty folder, worker start-up included; 1000 extrapolated "
        "linearly from the per-demo time (start-up counted once per run, so the extrapolation is slightly pessimistic).",
        "",
        "| workers | wall time (s) | s per demo | plans tried | 1000 demos (extrapolated, min) |",
        "|---|---|---|---|---|",
    ]
    for workers, wall, attempts in rows:
        lines.append(f"| {workers} | {wall:.1f} | {wall / args.count:.3f} | {attempts} | {1000 * wall / args.count / 60:.1f} |")
    lines += ["", "Target: 1000 demonstrations in at most 10 minutes on this 2-core machine."]
    write_atomic(Path(__file__).with_name("demos_results.md"), "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()

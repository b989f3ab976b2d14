"""Benchmark of the TP-GMM: fit (70 demos x 200 steps, 4 frames, K = 5, D = 4), reproduce, scaling.

Run: .venv/bin/python benchmarks/bench_tp_gmm.py [--repeats N]
Writes benchmarks/tp_gmm_results.md (median of repeats). Data are the synthetic wipes of
icub_drake.learning.synthetic, post-processed like recordings, so EM iterates as it will on real data.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

from icub_drake.learning.synthetic import make_wipe_demos
from icub_drake.learning.tp_gmm import TaskParameterizedGMM

OUT = Path(__file__).resolve().parent / "tp_gmm_results.md"
FIT_TARGET_S = 0.3
REPRODUCE_TARGET_MS = 1.0


def median_time(fn, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args(argv)

    X, A, b = make_wipe_demos(1000, n_steps=200, random_state=0)
    lines = [
        "# TP-GMM benchmark",
        "",
        f"- command: `{' '.join([Path(sys.executable).name, *sys.argv])}`",
        f"- date: {datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')}",
        f"- machine: {platform.platform()}, {platform.processor() or platform.machine()}, "
        f"os.cpu_count() = {os.cpu_count()}, Python {platform.python_version()}, numpy {np.__version__}",
        f"- median of {args.repeats} repeats; data: synthetic wipes, 200 steps, 4 frames, D = 4, K = 5",
        "",
    ]

    model = TaskParameterizedGMM(n_components=5).fit(X[:70], A[:70], b[:70])
    fit_s = median_time(lambda: TaskParameterizedGMM(n_components=5).fit(X[:70], A[:70], b[:70]), args.repeats)
    t = X[0, :, 0]
    rows = ["| operation | median | target | EM iterations |", "|---|---|---|---|",
            f"| fit, 70 demos x 200 steps | {fit_s * 1e3:.1f} ms | <= {FIT_TARGET_S * 1e3:.0f} ms | {model.n_iter_} |"]
    for method in ("product-then-gmr", "gmr-then-product"):
        model.reproduce(t, A[70], b[70], method=method)  # warm-up
        rep_s = median_time(lambda: model.reproduce(t, A[70], b[70], method=method), max(args.repeats, 200))
        rows.append(f"| reproduce 200 steps, {method} | {rep_s * 1e3:.3f} ms | <= {REPRODUCE_TARGET_MS:.0f} ms | |")

    def cold():  # a new time grid each call: the per-frame GMR is recomputed
        model._local_gmr = None
        model.reproduce(t, A[70], b[70], method="gmr-then-product")

    rows.append(f"| reproduce 200 steps, gmr-then-product, new time grid | {median_time(cold, max(args.repeats, 200)) * 1e3:.3f} ms | <= {REPRODUCE_TARGET_MS:.0f} ms | |")
    for method in ("product-then-gmr", "gmr-then-product"):
        batch_s = median_time(lambda: model.reproduce(t, A[:200], b[:200], method=method), args.repeats)
        rows.append(f"| reproduce batch of 200 frame sets, {method} | {batch_s * 1e3:.2f} ms | | |")
    lines += rows + ["", "## fit time against the number of demonstrations", "",
                     "| demos | samples | median fit | EM iterations | fit / iterations (incl. setup) |", "|---|---|---|---|---|"]
    for n in (10, 70, 300, 1000):
        m = TaskParameterizedGMM(n_components=5).fit(X[:n], A[:n], b[:n])
        s = median_time(lambda: TaskParameterizedGMM(n_components=5).fit(X[:n], A[:n], b[:n]), args.repeats if n < 1000 else 3)
        lines.append(f"| {n} | {n * 200} | {s * 1e3:.1f} ms | {m.n_iter_} | {s / m.n_iter_ * 1e3:.2f} ms |")
    text = "\n".join(lines) + "\n"
    args.out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

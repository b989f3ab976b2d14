"""What the canonical view costs: the shipped network's latency per image with and without it, measured in one run.

A head turned to the corner of the randomised ranges (neck pitch +3°, yaw −3°, eyes +2°) over a table 3 cm
lower looks at a sampled sweep; the estimator is the shipped network read through `make_estimator` (batch
1, one torch thread, as in an episode): once with ``view="camera"`` (the image as it is) and once with
``view="canonical"`` (the image carried to the default head's view first). Median of `--repeats` calls
after warm-up, the two alternating; also the time to build the view's lookup map (once per episode).
Writes benchmarks/canonical_view_results.md.

    .venv/bin/python benchmarks/bench_canonical_view.py [--repeats 200]
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import statistics
import sys
import time
from pathlib import Path

RESULTS = Path(__file__).with_name("canonical_view_results.md")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=200, help="timed calls per reader (default: 200)")
    args = parser.parse_args(argv)
    import numpy as np
    import torch

    from icub_drake.appearance import moved
    from icub_drake.config import load_scenario
    from icub_drake.dirt.sampling import episode_dirt
    from icub_drake.estimators import make_estimator
    from icub_drake.eye_view import EyeView
    from icub_drake.io import write_atomic
    from icub_drake.perception.canonical_view import CanonicalView

    scene = moved(load_scenario(), neck_pitch_deg=3.0, neck_yaw_deg=-3.0, eyes_tilt_deg=2.0, table_dz_m=-0.03)
    image = EyeView(scene).render(episode_dirt("sweep", seed=100))
    readers = {view: make_estimator("cnn", "sweep", scene, 0, task_per_look=True, view=view)[0]
               for view in ("camera", "canonical")}
    torch.set_num_threads(1)
    times: dict[str, list[float]] = {view: [] for view in readers}
    for i in range(args.repeats + 5):
        for view, reader in readers.items():
            t0 = time.perf_counter()
            reader(image)
            if i >= 5:
                times[view].append(time.perf_counter() - t0)
    build = []
    for _ in range(20):
        t0 = time.perf_counter()
        CanonicalView.of(scene)
        build.append(time.perf_counter() - t0)
    ms = {view: 1e3 * statistics.median(t) for view, t in times.items()}
    lines = [
        "# The canonical view: cost per image", "",
        f"Measured {datetime.date.today().isoformat()} on {platform.machine()} with {os.cpu_count()} cores "
        f"({platform.platform()}), torch {torch.__version__}, numpy {np.__version__}; command "
        f"`{' '.join(['.venv/bin/python', 'benchmarks/bench_canonical_view.py', *sys.argv[1:]])}`.", "",
        "| reader (shipped network, batch 1, 1 torch thread) | latency per image, median (ms) |",
        "|---|---|",
        f"| the camera's image as it is (`view=\"camera\"`) | {ms['camera']:.2f} |",
        f"| carried to the default head's view first (`view=\"canonical\"`) | {ms['canonical']:.2f} |",
        f"| building the view's lookup map, once per episode | {1e3 * statistics.median(build):.1f} |", "",
        f"Median of {args.repeats} calls each, the two readers alternating. Target: ≤ 15 ms per image.",
    ]
    write_atomic(RESULTS, "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""`icub-drake demos`: generate the demonstration dataset (see icub_drake.demonstrations.dataset).

    icub-drake demos --count 1000 --seed 0 --out datasets/icub1000 [--workers 2]
    icub-drake demos --out datasets/icub1000 --fig4 FILE.npz      # export the Fig. 4 split of a dataset
    icub-drake demos --count 1000 --out datasets/whole1000 --scenario both_arms   # whole-table demos, per arm

A rerun with the same arguments completes an interrupted dataset (done demos are skipped).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from icub_drake.appearance import FAMILIES_HELP
from icub_drake.campaign.seeds import seed_arg


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--count", type=int, default=1000, help="number of demonstrations, even (default 1000)")
    parser.add_argument("--seed", type=seed_arg, default=0, help="dataset seed (default 0)")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR", help="dataset folder")
    parser.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    parser.add_argument("--scenario", default="default",
                        help="scenario name (default: default); where both arms work (both_arms), each demo is one "
                             "arm's half of a whole table, seen through that arm's view (DATASET.md)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--randomize", default="", metavar="FAMILIES",
                        help="draw per demonstration, from documented ranges, the scene's look: comma-separated among "
                             f"{FAMILIES_HELP} (default: none, the plain table)")
    parser.add_argument("--fig4", type=Path, metavar="FILE", help="instead: export the dataset's 500/200 split as the "
                        "npz `icub-drake tpgmm-study --dataset` reads")
    parser.add_argument("--task", default="wipe", choices=("wipe", "sweep", "both"), help="task of the --fig4 export (default wipe)")


def run(args) -> int:
    import datetime
    import json
    import platform
    import time

    import icub_drake
    from icub_drake.io import write_atomic

    if args.fig4 is not None:
        from icub_drake.demonstrations.export import export_fig4

        info = export_fig4(args.out, args.fig4, task=args.task)
        print(f"wrote {args.fig4}: {info['n_train']} fit / {info['n_val']} val {args.task} demonstrations")
        return 0
    if args.workers < 1:
        raise ValueError(f"--workers {args.workers}: expected at least 1")
    if args.out.exists() and not args.out.is_dir():
        raise ValueError(f"--out {args.out}: is a file; expected a dataset folder (new, or one to complete)")
    from icub_drake.appearance import parse_families
    from icub_drake.demonstrations.dataset import generate

    families = parse_families(args.randomize) if args.randomize else ()
    start = time.perf_counter()
    result = generate(args.out, args.count, args.seed, args.workers, args.scenario, progress=not args.no_progress,
                      randomize=families)
    wall = time.perf_counter() - start
    # A resumed run adds its time to the earlier runs' (kept in provenance.json), so that the figure stays the
    # data set's whole generation time.
    earlier = _read_provenance(Path(args.out) / "provenance.json") if result["skipped"] else {}
    wall_total = wall + float(earlier.get("wall_time_s", 0.0))
    provenance = {
        "command": f"icub-drake demos --count {args.count} --seed {args.seed} --out {args.out} --workers {args.workers}"
                   + (f" --scenario {args.scenario}" if args.scenario != "default" else "")
                   + (f" --randomize {','.join(families)}" if families else ""),
        "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "machine": platform.platform(), "processor": platform.processor(), "python": platform.python_version(),
        "package_version": icub_drake.__version__, "wall_time_s": round(wall_total, 2),
        "runs": int(earlier.get("runs", 1)) + 1 if earlier else 1, **result,
    }
    write_atomic(Path(args.out) / "provenance.json", json.dumps(provenance, indent=1) + "\n")
    print(f"{result['made']} demos made, {result['skipped']} already done, in {wall:.1f} s; wrote {args.out}")
    return 0


def _read_provenance(path: Path) -> dict:
    """The provenance an earlier run wrote, or {} when there is none to read."""
    import json

    try:
        earlier = json.loads(path.read_text())
    except (OSError, ValueError):
        return {}
    return earlier if isinstance(earlier, dict) else {}

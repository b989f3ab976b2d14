"""`icub-drake dagger-looks`: closed-loop episodes driven by a network, each look recorded with the
teacher's plans for the table it shows (the first half of a DAgger step; `dagger-set` is the second)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from icub_drake.campaign.seeds import parse_seeds
    from icub_drake.dirt.sampling import LENTIL_LAYOUTS

    parser.add_argument("--task", choices=("wipe", "sweep"), required=True, help="the task of every episode")
    parser.add_argument("--seeds", type=parse_seeds, required=True,
                        help="episode seeds: A-B, A,B,… or both (use seeds no campaign reports)")
    parser.add_argument("--ckpt", help="the network that drives (default: models/estimator/default.safetensors)")
    parser.add_argument("--redraws", type=int, default=8,
                        help="teacher plans per look: the first labels it, the closest scores it (default 8)")
    parser.add_argument("--timing", choices=("default", "short"), default="default",
                        help="pass timing (default default; short is for smoke runs)")
    parser.add_argument("--appearance", default="plain", metavar="plain|random|FAMILIES",
                        help="each episode's scene, drawn from its seed as `evaluate --appearance` draws it (default: plain)")
    parser.add_argument("--layout", choices=sorted(LENTIL_LAYOUTS),
                        help="sweeps only: every table of this lentil layout (default: drawn with the sampler's shares)")
    parser.add_argument("--workers", type=int, default=2, help="episodes at once (default 2)")
    parser.add_argument("--out", required=True, help="folder for the look files (seed<S>_look<k>.json, _raw.png, .png)")


def run(args) -> int:
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from icub_drake.config import DEFAULT_CHECKPOINT
    from icub_drake.dagger import record_looks

    checkpoint = args.ckpt or str(DEFAULT_CHECKPOINT)  # dagger-looks serves the right arm's station
    if not Path(checkpoint).is_file():
        raise FileNotFoundError(f"--ckpt {checkpoint}: no such file")
    if args.redraws < 1 or args.workers < 1:
        raise ValueError(f"--redraws {args.redraws}, --workers {args.workers}: expected at least 1 each")
    if not args.seeds:
        raise ValueError("--seeds: expected at least one seed")
    if args.layout is not None and args.task != "sweep":
        raise ValueError(f"--layout {args.layout} with --task {args.task}; a lentil layout is for sweeps")
    from icub_drake.appearance import appearance_families

    appearance_families(args.appearance)  # a bad value refused before any episode
    Path(args.out).mkdir(parents=True, exist_ok=True)
    rows, failed = [], 0
    # Spawned, not forked: the parent may hold Drake's and torch's threads.
    with ProcessPoolExecutor(max_workers=args.workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = [pool.submit(record_looks, s, args.task, checkpoint, args.out, args.redraws, timing=args.timing,
                               appearance=args.appearance, layout=args.layout)
                   for s in args.seeds]
        for seed, future in zip(args.seeds, futures):
            try:
                looks, status = future.result()
            except Exception as exc:  # noqa: BLE001 - one broken episode must not lose the others' looks
                failed += 1
                print(f"seed {seed}: failed ({type(exc).__name__}: {exc})", file=sys.stderr, flush=True)
                continue
            print(f"seed {seed}: {status}, {len(looks)} looks", file=sys.stderr, flush=True)
            rows += looks
    print("| seed | look | on the table | network's task | position error, one plan / closest of the redraws (cm) "
          "| angle error, one / closest (rad) | in the bin after the pass |\n|---|---|---|---|---|---|---|")
    for r in rows:
        err = (f"{100 * r['pos_one']:.1f} / {100 * r['pos_best']:.1f} | {r['ang_one']:.2f} / {r['ang_best']:.2f}"
               if "pos_one" in r else "no teacher plan | —")
        fraction = f"{100 * r['in_bin_after']:.0f} %" if r.get("in_bin_after") is not None else "—"
        print(f"| {r['seed']} | {r['look']} | {r['n']} | {r['task']} | {err} | {fraction} |")
    print(f"wrote {len(rows)} looks of {len(args.seeds) - failed} episodes to {args.out}")
    return 3 if failed else 0

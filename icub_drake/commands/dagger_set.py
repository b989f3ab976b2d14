"""`icub-drake dagger-set`: a data set with the closed loop's later looks added to its "fit" split, labelled
by the teacher (the second half of a DAgger step; train on it with `icub-drake train --dataset OUT`)."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from icub_drake.campaign.seeds import parse_seeds

    parser.add_argument("--dataset", required=True, action="append", type=Path,
                        help="a data set folder (`icub-drake demos --out`); repeatable: the sets' splits are joined")
    parser.add_argument("--looks", type=Path, action="append", default=[],
                        help="a folder `icub-drake dagger-looks` wrote (repeatable)")
    parser.add_argument("--looks-from", type=Path, action="append", default=[],
                        help="an earlier set this command wrote: its later looks, as labelled then (repeatable)")
    parser.add_argument("--hold-out", type=parse_seeds, default="",
                        help="seeds whose looks stay out, to score the result on them (default: none)")
    parser.add_argument("--repeat", type=int, default=3, help="times each look enters the fit split (default 3)")
    parser.add_argument("--out", required=True, help="the .npz to write")


def run(args) -> int:
    from icub_drake.dagger import dagger_set

    if not args.looks and not args.looks_from:
        raise ValueError("give at least one --looks folder or --looks-from set")
    counts = dagger_set(args.dataset, args.out, args.looks, args.looks_from, args.hold_out, args.repeat)
    print(f"wrote {args.out}: {counts['demonstrations']} demonstrations of {len(args.dataset)} data set(s) + "
          f"{counts['later_looks']} later looks "
          f"(x{args.repeat} in fit: {counts['fit']}); {counts['held_out']} held-out looks left out")
    return 0

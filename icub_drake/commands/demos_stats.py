"""`icub-drake demos-stats`: the statistics table of a data set of demonstrations (Markdown)."""

from __future__ import annotations

import argparse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--dataset", default="datasets/icub1000",
                        help="a data set folder written by `icub-drake demos` (default datasets/icub1000)")


def run(args) -> int:
    from icub_drake.demonstrations.dataset import load_dataset
    from icub_drake.demonstrations.statistics import statistics_table

    print(f"`{args.dataset}`\n\n" + statistics_table(load_dataset(args.dataset)))
    return 0

"""`icub-drake compare A B`: two campaign folders on the seeds both completed, as a Markdown table."""

from __future__ import annotations

import argparse
from pathlib import Path


def pair_arg(text: str) -> tuple[str, str]:
    a, _, b = text.partition(",")
    if not a or not b or "," in b:
        raise argparse.ArgumentTypeError(f"expected two conditions as A,B (e.g. cnn,truth), got {text!r}")
    return a, b


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("a", type=Path, help="a campaign folder (`icub-drake evaluate --out`)")
    parser.add_argument("b", type=Path, help="another, or the same one with --pair")
    parser.add_argument("--pair", type=pair_arg, metavar="CA,CB",
                        help="compare condition CA of A with CB of B (default: each condition with itself)")


def run(args) -> int:
    from icub_drake.campaign.compare import comparison_table

    print(comparison_table(args.a, args.b, args.pair))
    return 0

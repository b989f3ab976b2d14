"""`icub-drake overlay`: a Fig. 5-style drawing of one demonstration (frames and trajectory on its image)."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--dataset", type=Path, required=True, metavar="DIR", help="dataset folder (icub-drake demos)")
    parser.add_argument("--index", type=int, required=True, help="demo index")
    parser.add_argument("--out", type=Path, required=True, metavar="PNG", help="output image")
    parser.add_argument("--scale", type=int, default=2, help="upscaling of the 320x240 image (default 2)")


def run(args) -> int:
    from icub_drake.demonstrations.overlay import overlay_demo
    from icub_drake.io import write_png

    if args.scale < 1:
        raise ValueError(f"--scale {args.scale}: expected at least 1")
    write_png(args.out, overlay_demo(args.dataset, args.index, args.scale))
    print(f"wrote {args.out}")
    return 0

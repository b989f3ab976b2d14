"""`icub-drake diagram`: write the station diagram's picture."""

from __future__ import annotations

import argparse

from icub_drake.config import REPO_ROOT


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scenario", default="default", help="scenario name or YAML path (default: default)")
    parser.add_argument("--out", default=str(REPO_ROOT / "diagrams" / "station.svg"), help="SVG path (default: diagrams/station.svg)")
    parser.add_argument("--depth", type=int, default=1, help="how many levels of sub-diagrams to expand (default: 1)")


def run(args) -> int:
    from icub_drake.config import load_scenario
    from icub_drake.diagram_svg import write_diagram_svg
    from icub_drake.station import build_station

    station = build_station(load_scenario(args.scenario))
    print(f"wrote {write_diagram_svg(station.diagram, args.out, args.depth)}")
    return 0

"""`icub-drake diagram`: write the station's or the episode's diagram picture."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--which", choices=("station", "episode"), default="station",
                        help="the station alone or the whole closed-loop episode (default station)")
    parser.add_argument("--scenario", default="default", help="scenario name or YAML path (default: default)")
    parser.add_argument("--out", help="SVG path (default: diagrams/<which>.svg in the current folder)")
    parser.add_argument("--depth", type=int, default=1, help="how many levels of sub-diagrams to expand (default: 1)")


def episode_diagram(scenario):
    """The episode diagram on a sample wipe, with the ground-truth estimator (no network is loaded): one per
    working arm."""
    from icub_drake.dirt.sampling import episode_dirt
    from icub_drake.episode import build_episode
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import load_models

    spec = episode_dirt("wipe", seed=0, arms=scenario.arms)
    estimator, uses_dirt = make_estimator("truth", "wipe", scenario, 0)
    return build_episode(scenario, spec, estimator, load_models(), uses_dirt=uses_dirt).diagram


def run(args) -> int:
    from icub_drake.config import load_scenario
    from icub_drake.diagram_svg import write_diagram_svg
    from icub_drake.station import build_station

    scenario = load_scenario(args.scenario)
    diagram = build_station(scenario).diagram if args.which == "station" else episode_diagram(scenario)
    out = args.out or Path("diagrams") / f"{args.which}.svg"
    print(f"wrote {write_diagram_svg(diagram, out, args.depth)}")
    return 0

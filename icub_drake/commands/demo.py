"""`icub-drake demo`: build the station, render the right eye at home, write a run folder.

The run folder holds the camera image (`rgb.png`), the depth image (`depth.png`, near = bright), the
diagram picture (`station.svg`), the resolved scenario (`scenario.yaml`) and `run.json` saying how the
run was made. Later issues turn this into a full cleaning episode.
"""

from __future__ import annotations

import argparse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scenario", default="default", help="scenario name or YAML path (default: default)")
    parser.add_argument("--out", default="runs/demo", help="run folder (default: runs/demo)")


def run(args) -> int:
    import datetime
    import json
    import platform
    from pathlib import Path

    import numpy as np
    import yaml

    import icub_drake
    from icub_drake.config import load_scenario, scenario_to_dict
    from icub_drake.diagram_svg import GraphvizMissing, write_diagram_svg
    from icub_drake.io import write_atomic, write_png
    from icub_drake.station import build_station

    out = Path(args.out)
    scenario = load_scenario(args.scenario)
    station = build_station(scenario)
    diagram = station.diagram
    context = diagram.CreateDefaultContext()
    diagram.GetInputPort("right_arm.position_commanded").FixValue(context, station.home_positions)
    diagram.GetInputPort("right_arm.torque_feedforward").FixValue(context, np.zeros(7))
    rgb = diagram.GetOutputPort("camera.rgb_image").Eval(context).data[:, :, :3]
    depth = diagram.GetOutputPort("camera.depth_image").Eval(context).data[:, :, 0]
    finite = np.isfinite(depth)
    near, far = (np.nanmin(depth[finite]), np.nanmax(depth[finite])) if finite.any() else (0.0, 1.0)
    depth_u8 = np.where(finite, 255 * (far - depth) / max(far - near, 1e-9), 0).clip(0, 255).astype(np.uint8)

    written = [write_png(out / "rgb.png", np.ascontiguousarray(rgb)),
               write_png(out / "depth.png", np.repeat(depth_u8[:, :, None], 3, axis=2))]
    try:
        written.append(write_diagram_svg(diagram, out / "station.svg"))
    except GraphvizMissing as exc:
        print(f"warning: {exc}")
    written.append(write_atomic(out / "scenario.yaml", yaml.safe_dump(scenario_to_dict(scenario), sort_keys=False)))
    info = {
        "command": "icub-drake demo",
        "scenario": scenario.name,
        "package_version": icub_drake.__version__,
        "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "machine": platform.platform(),
        "camera_pose_X_WC": station.X_WC.GetAsMatrix4().round(6).tolist(),
        "image_mean_rgb": rgb.reshape(-1, 3).mean(axis=0).round(2).tolist(),
    }
    written.append(write_atomic(out / "run.json", json.dumps(info, indent=1)))
    for path in written:
        print(f"wrote {path}")
    return 0

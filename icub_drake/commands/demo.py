"""`icub-drake demo`: what `make demo` runs — the station's view, then one wipe and one sweep episode.

Writes ``<out>/station/`` (the right eye's image at home, its depth image, the diagram, the resolved
scenario, ``run.json``) and ``<out>/wipe/``, ``<out>/sweep/`` (episode run folders, see
`icub_drake.simulate`), driven by the shipped estimator and TP-GMMs, and prints the headline figures.
"""

from __future__ import annotations

import argparse

from icub_drake.commands.simulate import passes_arg
from icub_drake.tasks import MAX_PASSES

DEMO_SEEDS = {"wipe": 11, "sweep": 12}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scenario", default="default", help="scenario name or YAML path (default: default)")
    parser.add_argument("--out", default="runs/demo", help="run folder (default: runs/demo)")
    parser.add_argument("--frames", choices=("cnn", "truth"), default="cnn", help="cnn (default): the shipped estimator")
    parser.add_argument("--passes", type=passes_arg, default=3, metavar="N|auto",
                        help=f"passes of each episode, 1 to {MAX_PASSES} or auto (default 3, the paper's)")
    parser.add_argument("--station-only", action="store_true", help="only render the station (no episodes)")


def render_station(scenario, out) -> list:
    """The station folder: rgb.png, depth.png, station.svg, scenario.yaml, run.json; returns the paths."""
    import datetime
    import json
    import platform

    import numpy as np
    import yaml

    import icub_drake
    from icub_drake.config import scenario_to_dict
    from icub_drake.diagram_svg import GraphvizMissing, write_diagram_svg
    from icub_drake.io import write_atomic, write_png
    from icub_drake.station import build_station

    station = build_station(scenario)
    diagram = station.diagram
    context = diagram.CreateDefaultContext()
    for side in station.robot.arms:
        diagram.GetInputPort(f"{side}_arm.position_commanded").FixValue(context, station.arm_home(side))
        diagram.GetInputPort(f"{side}_arm.torque_feedforward").FixValue(context, np.zeros(7))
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
    return written


def _size(n: int) -> str:
    return f"{n / 1e6:.1f} MB" if n >= 1e5 else f"{n / 1e3:.0f} kB"


def _pictures(folder) -> list:
    """(path, what it shows) of an episode folder's pictures and videos that exist."""
    shown = [("episode.mp4", "the eye with its plan, the overview and the close-up, H.264 video"),
             ("replay.html", "Meshcat replay with the dirt, open in a browser")]
    shown += [(p.name, f"look {p.stem.split('_')[1]} with the predicted frames and path")
              for p in sorted(folder.glob("pass_*.png"))]
    return [(folder / name, what) for name, what in shown if (folder / name).is_file()]


def run(args) -> int:
    from pathlib import Path

    import numpy as np

    from icub_drake.config import load_scenario
    from icub_drake.dirt.sampling import sample_dirt
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import load_models, simulate_episode
    from icub_drake.tasks import CLEANED_KEY

    out = Path(args.out)
    scenario = load_scenario(args.scenario)
    for path in render_station(scenario, out / "station"):
        print(f"wrote {path}")
    if args.station_only:
        return 0
    models = load_models()
    lines = []
    for task, seed in DEMO_SEEDS.items():
        spec = sample_dirt(np.random.default_rng(seed), task)
        estimator, uses_dirt = make_estimator(args.frames, task, scenario, seed)
        print(f"{task}: simulating {args.passes} passes ({args.frames} frames, seed {seed}) ...")
        metrics = simulate_episode(scenario, spec, estimator, uses_dirt, models, passes=args.passes, out=out / task,
                                   seed=seed, command=f"icub-drake demo --frames {args.frames}")
        key = CLEANED_KEY[task]
        per_pass = " → ".join(f"{p[key]:.0%}" for p in metrics["passes"])
        lines.append(f"  {task}: {key.replace('_', ' ')} {per_pass}; predicted task {metrics['task_predicted'][0]}; "
                     f"peak force {max(p['max_contact_force_N'] for p in metrics['passes']):.1f} N; "
                     f"{metrics['wall_time_s']:.0f} s, {metrics['realtime_factor']:.2f}× real time")
        lines += [f"    {path} ({what}, {_size(path.stat().st_size)})" for path, what in _pictures(out / task)]
        if metrics["status"] != "complete":
            break
    print("results:")
    print("\n".join(lines))
    return 0

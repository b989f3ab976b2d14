"""Where the flat sponge reaches at the table's front edge: for each table point near the edge, whether
`sponge_ik` finds the face flat there (with its preferred yaw), and the sponge's yaw (degrees) if so.
The map behind `demonstrations.teacher.edge_reach_x` (taken 5 mm inside what it finds).

    .venv/bin/python experiments/reach/edge_reach.py [--height 0.0]

`--height` lifts the points above the table top (m): the map behind the teacher's `_EDGE_LIFT`.
"""

from __future__ import annotations

import argparse

import numpy as np


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--height", type=float, default=0.0, help="above the table top, m (default 0)")
    args = ap.parse_args(argv)
    from icub_drake.config import load_scenario
    from icub_drake.robot.ik import sponge_ik
    from icub_drake.station import build_station, sponge_face_frame

    scenario = load_scenario("default")
    station = build_station(scenario, camera=False)
    plant, face, joints = station.plant, sponge_face_frame(station), station.robot.arm_joints
    context = plant.CreateDefaultContext()
    z = scenario.table.xyz[2] + args.height
    xs, ys = np.arange(-0.19, -0.129, 0.005), np.arange(0.0, 0.261, 0.02)
    print(f"sponge yaw (deg) where the face lies flat at height {args.height} m; '.': no flat pose (the table's edge is x = -0.15)")
    print("| y \\ x | " + " | ".join(f"{x:.3f}" for x in xs) + " |")
    print("|---" * (len(xs) + 1) + "|")
    for y in ys:
        cells = []
        for x in xs:
            try:
                q = sponge_ik(plant, context, face, joints, np.array([x, y, z]))
            except ValueError:
                cells.append(".")
                continue
            full = plant.GetPositions(context).copy()
            full[[j.position_start() for j in joints]] = q
            plant.SetPositions(context, full)
            R = face.CalcPoseInWorld(context).rotation().matrix()
            cells.append(f"{np.degrees(np.arctan2(-R[1, 0], -R[0, 0])):.0f}")
        print(f"| {y:.2f} | " + " | ".join(cells) + " |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""The right arm's flat-sponge reach on tables higher than the default, for a few torso pitches: of the
points the shipped reach map (`icub_drake.reach`) promises, how many `sponge_ik` still puts the face flat
on, and how close the elbow comes to its limit at the front edge (where sweeps end).

    .venv/bin/python experiments/reach/higher_tables.py [--dz 0,0.01,0.02,0.03] [--pitch -10,-5,0,5,10]

Prints a markdown table: per table lift (m) and torso pitch (deg, + leans forward), the map's points
reached flat (of a 1 cm grid), the front-edge points reached (those of `reach.edge_reach_x`), and the
largest elbow angle (deg; its limit is 106°) over the front-edge points, and where the lost points lie.
"""

from __future__ import annotations

import argparse

import numpy as np


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dz", default="0,0.01,0.02,0.03", help="table lifts, m, comma-separated")
    ap.add_argument("--pitch", default="-10,-5,0,5,10", help="torso pitches, deg, comma-separated")
    ap.add_argument("--roll", type=float, default=0.0, help="torso roll, deg")
    args = ap.parse_args(argv)
    from icub_drake import reach
    from icub_drake.appearance import moved
    from icub_drake.config import load_scenario
    from icub_drake.robot.ik import sponge_ik
    from icub_drake.station import build_station, sponge_face_frame

    base = load_scenario("default")
    xs, ys = np.arange(-0.29, -0.139, 0.01), np.arange(-0.03, 0.271, 0.01)
    grid = np.array([[x, y] for x in xs for y in ys])
    on_map = reach.reachable(np.c_[grid, np.full(len(grid), base.table.xyz[2])], base.table.xyz[2])
    grid = grid[on_map]
    edge_y = np.arange(0.0, 0.261, 0.02)
    edge = np.c_[reach.edge_reach_x(edge_y), edge_y]
    print(f"{len(grid)} map points (1 cm grid), {len(edge)} front-edge points; elbow limit 106°")
    print("| lift (cm) | torso pitch (°) | map points flat | edge points flat | elbow at the edge, max (°) | points lost |")
    print("|---|---|---|---|---|---|")
    for dz in (float(v) for v in args.dz.split(",")):
        for pitch in (float(v) for v in args.pitch.split(",")):
            scenario = moved(base, table_dz_m=dz)  # the table and its bin; the torso set here, unvalidated
            scenario.fixed_joints_deg["torso_pitch"] = pitch
            scenario.fixed_joints_deg["torso_roll"] = args.roll
            station = build_station(scenario, camera=False)
            plant, face, joints = station.plant, sponge_face_frame(station), station.robot.arm_joints
            context = plant.CreateDefaultContext()
            z = scenario.table.xyz[2]

            def solve(xy, seed=None):
                try:
                    return sponge_ik(plant, context, face, joints, np.array([xy[0], xy[1], z]), q_seed=seed)
                except ValueError:
                    return None

            lost = np.array([p for p in grid if solve(p) is None]).reshape(-1, 2)
            n_map = len(grid) - len(lost)
            elbows = [q[3] for q in (solve(p) for p in edge) if q is not None]
            worst = f"{np.degrees(max(elbows)):.1f}" if elbows else "-"
            where = ", ".join(f"x {x:.2f}: y {lost[lost[:, 0] == x, 1].min():.2f}…{lost[lost[:, 0] == x, 1].max():.2f}"
                              for x in np.unique(lost[:, 0])) or "-"
            print(f"| {dz * 100:+.0f} | {pitch:+.1f} | {n_map} of {len(grid)} | {len(elbows)} of {len(edge)} | {worst} | {where} |",
                  flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

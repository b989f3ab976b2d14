"""Does a stroke that first brings the far right corner's lentils to the table's edge, then carries them
along it to the drop, bin them whole in one pass?

The teacher's strokes for the far right corner of the workspace (x < −0.235, y > 0.215: the arm cannot
get behind it) come in at 20° to a drop at y 0.25–0.27 and slide a lentil or two along the edge past
y 0.30, out of the sponge's reach (`corner_yield.py --where back-right:1`). This plans, for a target
group there, two straight strokes in one contact: from behind the group to the edge at y = `--via-y`
(the intermediate frame), then along the edge to the drop at y = `--drop-y`; every other table as the
teacher does. Each corner group alone, the teacher's frames through the shipped TP-GMM, two passes.

    .venv/bin/python experiments/sweep_groups/edge_first.py [--via-y 0.22] [--drop-y 0.25] [--copies 3]
"""

from __future__ import annotations

import argparse
import sys
import warnings
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))


def patch(via_y: float, drop_y: float, via_back: float) -> None:
    """Replace `Teacher.plan_sweep`, in this process, by one that plans the edge-first stroke for a
    target group in the far right corner."""
    import numpy as np

    from icub_drake.demonstrations import teacher as T

    original = T.Teacher.plan_sweep

    def plan_sweep(self, spec, rng):
        lentils = spec.points()
        target = T.target_group(lentils)
        c = lentils[target].mean(axis=0)
        if not T.in_far_right(c):
            return original(self, spec, rng)
        via = np.array([float(T.edge_reach_x(via_y)) - via_back, via_y]) + rng.normal(0, 0.003, 2)
        drop = np.array([float(T.edge_reach_x(drop_y)) - rng.uniform(0.0, 0.004), drop_y]) + rng.normal(0, 0.003, 2)
        drop = T.clip_to_contact(drop, front_margin=0.0, edge=True)[0]
        u = (via - c) / np.linalg.norm(via - c)
        behind = ((lentils[target] - via) @ u).min()
        start = T.clip_to_contact(via + (behind - T.sponge_reach(u) - rng.uniform(0.005, 0.02)) * u)[0]
        v_mean = rng.uniform(0.07, 0.14)
        segs = []
        self._descend(rng, start, float(np.arctan2(u[1], u[0])), segs)
        p0, pv, p1 = (np.array([*p, self.z]) for p in (start, via, drop))
        t1 = self._stroke_time(rng, p0, pv, v_mean)
        # The intermediate frame is the point at the median contact time: both strokes take as long.
        segs.append(T.Segment("stroke", t1, T._within_reach(T._line(p0, pv)), pv))
        segs.append(T.Segment("stroke", t1, T._within_reach(T._line(pv, p1)), p1))
        d1 = p1[:2] - pv[:2]
        self._lift(rng, drop, float(np.arctan2(d1[1], d1[0])), segs)
        params = {"n_strokes": 2, "drop_y": float(drop[1]), "heading": float(np.arctan2(u[1], u[0])),
                  "lentils_in_lane": int(target.sum()), "v_mean": v_mean, "start_deviation": 0.0}
        return self._finish(rng, "sweep", segs, params)

    T.Teacher.plan_sweep = plan_sweep


def run(name, copy, via_y, drop_y, via_back):
    warnings.filterwarnings("ignore")
    patch(via_y, drop_y, via_back)
    import corner_yield

    return corner_yield.run(name, copy)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--via-y", type=float, default=0.22)
    ap.add_argument("--via-back", type=float, default=0.0, help="the via point this far behind the edge reach (m)")
    ap.add_argument("--drop-y", type=float, default=0.25)
    ap.add_argument("--copies", type=int, default=3)
    ap.add_argument("--groups", default="back-right")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args(argv)
    jobs = [(n, k, args.via_y, args.drop_y, args.via_back) for n in args.groups.split(",") for k in range(args.copies)]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(run, *zip(*jobs)))
    print(f"via y {args.via_y}, drop y {args.drop_y}, via back {args.via_back}")
    for r in rows:
        print(r["group"], r["copy"], r["centre"], [f"{100 * b:.0f}" for b in r["in_bin"]], r["status"][:40])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""How much of one corner group does one of the teacher's strokes get into the bin?

The corners layout (`tests/data/layouts/corners.json`) holds four groups of five lentils, one at each
corner of the workspace. Four groups in three passes leave no slack: each stroke must bin its group
whole. This sweeps each group alone (the other three taken off the table), on the layout as written and
on jittered copies (`dirt.sampling.jittered`), with the teacher's frames, two passes, and
prints the lentils in the bin after each.

    .venv/bin/python experiments/sweep_groups/corner_yield.py [--copies 3] [--groups back-right] [--min-heading DEG] [--drop-y Y] [--workers 2]
    .venv/bin/python experiments/sweep_groups/corner_yield.py --where back-right:1   # one pass; where the lentils end
"""

from __future__ import annotations

import argparse
import warnings
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
CORNERS = REPO / "tests" / "data" / "layouts" / "corners.json"


def group_lentils(copy: int):
    """The corners layout (copy 0) or its jittered copy: [(name, lentils (5, 2))] per group, front-left
    first. "front" is the robot's side (larger x), "left" smaller y."""
    import numpy as np

    from icub_drake.demonstrations.teacher import lentil_groups
    from icub_drake.dirt.sampling import jittered
    from icub_drake.dirt.spec import load_dirt_spec

    layout = load_dirt_spec(CORNERS)
    labels = lentil_groups(layout.lentils)  # the groups of the layout as written
    lentils = jittered(layout, np.random.default_rng(copy), 0.005).lentils if copy else layout.lentils
    out = []
    for g in range(labels.max() + 1):
        c = lentils[labels == g].mean(axis=0)
        out.append((f"{'front' if c[0] > -0.23 else 'back'}-{'left' if c[1] < 0.14 else 'right'}", lentils[labels == g]))
    return sorted(out)


def _headings_from(deg: float | None) -> None:
    """The teacher's stroke directions widened to start at `deg` (its own: 20-65°), in this process."""
    if deg is None:
        return
    import numpy as np

    from icub_drake.demonstrations import teacher as T

    T.HEADINGS = np.deg2rad(np.arange(deg, 65.0 + 1e-9, 2.5))


def _drop_at(y: float | None) -> None:
    """Every sweep of the teacher ends at the drop point y (m), in this process."""
    if y is None:
        return
    import numpy as np

    from icub_drake.demonstrations import teacher as T

    T.DROP_YS, T.FAR_RIGHT_DROP_Y = np.array([y]), y


def run(name: str, copy: int, min_heading: float | None = None, drop_y: float | None = None) -> dict:
    warnings.filterwarnings("ignore")
    _headings_from(min_heading)
    _drop_at(drop_y)
    from icub_drake.config import load_scenario
    from icub_drake.dirt.spec import DirtSpec, dirt_from_dict
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import load_models, simulate_episode

    lentils = dict(group_lentils(copy))[name]
    spec = dirt_from_dict(DirtSpec("sweep", lentils=lentils).to_dict())
    scenario = load_scenario("default")
    estimator, uses_dirt = make_estimator("truth", "sweep", scenario, 1)
    m = simulate_episode(scenario, spec, estimator, uses_dirt, load_models(), passes=2, seed=1, progress=False,
                         video=False, replay=False)
    return {"group": name, "copy": copy, "centre": lentils.mean(axis=0).round(3).tolist(), "status": m["status"],
            "in_bin": [p["lentils_in_bin_fraction"] for p in m["passes"]]}


def where(name: str, copy: int, min_heading: float | None = None):
    """One pass of the teacher's frames on group `name` of copy `copy` alone: the lentils' positions
    after it, (5, 3) in the root frame (the bin lies under the table's edge at x −0.15)."""
    warnings.filterwarnings("ignore")
    _headings_from(min_heading)
    import numpy as np
    from pydrake.systems.analysis import Simulator

    from icub_drake.config import load_scenario
    from icub_drake.dirt.spec import DirtSpec, dirt_from_dict
    from icub_drake.estimators import make_estimator
    from icub_drake.robot.pass_plan import PassTiming
    from icub_drake.simulate import build_episode, load_models, run_pass

    spec = dirt_from_dict(DirtSpec("sweep", lentils=dict(group_lentils(copy))[name]).to_dict())
    scenario = load_scenario("default")
    estimator, uses_dirt = make_estimator("truth", "sweep", scenario, 1)
    episode = build_episode(scenario, spec, estimator, load_models(), uses_dirt=uses_dirt, overview=False,
                            meshcat=None, timing=PassTiming(), skip_clean=True, rest_lentils=True)
    simulator = Simulator(episode.diagram, episode.context)
    simulator.Initialize()
    run_pass(episode, simulator, 0)
    poses = episode.diagram.GetOutputPort("plant.body_poses").Eval(simulator.get_context())
    return np.array([poses[int(b.index())].translation() for b in episode.station.lentils])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--copies", type=int, default=3, help="the layout as written, then jittered copies")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--min-heading", type=float, default=None, metavar="DEG",
                    help="let the teacher's strokes head from DEG (its own: 20°; below 0 points them to the left)")
    ap.add_argument("--drop-y", type=float, default=None, metavar="Y",
                    help="end every stroke at the drop point y = Y (the teacher's: 0.20-0.27, 0.26 in the far right corner)")
    ap.add_argument("--groups", default=None, help="only these groups, comma-separated")
    ap.add_argument("--where", default=None, metavar="GROUP:COPY",
                    help="instead: one pass on that group alone, and where its lentils end")
    args = ap.parse_args(argv)
    names = [n for n, _ in group_lentils(0)]
    if args.where:
        name, _, copy = args.where.partition(":")
        if name not in names or not copy.isdigit():
            ap.error(f"--where {args.where}: expected GROUP:COPY with GROUP one of {', '.join(names)}")
        print(f"{name}, copy {copy}, after one pass: lentils at x, y, z (m)")
        for p in where(name, int(copy), args.min_heading):
            print(f"  {p[0]:+.3f} {p[1]:+.3f} {p[2]:+.3f}")
        return 0
    wanted = args.groups.split(",") if args.groups else names
    jobs = [(n, k, args.min_heading, args.drop_y) for n in wanted for k in range(args.copies)]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(run, *zip(*jobs)))
    print("| group | centre (x, y) | copy | in the bin after pass 1 / 2 | status |")
    print("|---|---|---|---|---|")
    for r in rows:
        bins = " / ".join(f"{100 * b:.0f} %" for b in r["in_bin"]) or "—"
        print(f"| {r['group']} | {r['centre']} | {r['copy']} | {bins} | {r['status'][:40]} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

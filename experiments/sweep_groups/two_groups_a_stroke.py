"""Would the teacher sweep tables of separate groups better if one stroke took two whole groups where it can?

The teacher (`demonstrations.teacher.sweep_line`) aims each sweep at the leftmost group of lentils where
two or more groups each hold a quarter of them, one group a pass. Four groups then need four passes; the
corners layout (`tests/data/layouts/corners.json`, a group at each corner of the workspace) has two
groups on the right that a single stroke at 20° carries together. The candidate rule, "pairs": where a
stroke's swath holds every lentil of two of the big groups, take the leftmost such pair (the pair with
the smallest mean y), else the leftmost group as now.

    .venv/bin/python experiments/sweep_groups/two_groups_a_stroke.py [--rule current|pairs ...] [--tables corners,groups] [--copies 6] [--groups-seeds 9011,9021] [--workers 2]

Runs 3-pass sweeps with the teacher's frames ("truth") on jittered copies of the corners layout (copy 0
as written, copy k every lentil moved by up to ±5 mm, `dirt.sampling.jittered`) and on tables
the sampler draws as small groups (`dirt.sampling.sample_lentils(rng(seed), layout="groups")`), for each
rule, and prints the lentils in the bin after each pass.
"""

from __future__ import annotations

import argparse
import itertools
import warnings
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
_CURRENT = None  # the teacher's own sweep_line, kept when a worker first swaps it


def sweep_line_pairs(lentils):
    """`teacher.sweep_line`, with the stroke that carries two whole big groups taken first where one does."""
    import numpy as np

    from icub_drake.demonstrations import teacher as T

    lentils = np.asarray(lentils, float).reshape(-1, 2)
    labels = T.lentil_groups(lentils)
    sizes = np.bincount(labels) if len(labels) else np.zeros(0, int)
    big = np.flatnonzero(sizes >= max(T.GROUP_MIN, T.GROUP_SHARE * len(lentils)))
    pairs = sorted(itertools.combinations(big, 2), key=lambda p: lentils[np.isin(labels, p), 1].mean())
    for pair in pairs:
        target = np.isin(labels, pair)
        for headings in (T.HEADINGS, T.STEEP_HEADINGS):
            _, drop, heading, half, mask = T._best_stroke(lentils, target, headings)
            if (mask & target).sum() == target.sum():
                return drop, heading, half, mask
    return _CURRENT(lentils)


def run(rule: str, table: str, index: int) -> dict:
    warnings.filterwarnings("ignore")
    import numpy as np

    from icub_drake.config import load_scenario
    from icub_drake.demonstrations import teacher as T
    from icub_drake.dirt.sampling import jittered, sample_lentils
    from icub_drake.dirt.spec import load_dirt_spec
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import load_models, simulate_episode

    global _CURRENT
    _CURRENT = _CURRENT or T.sweep_line
    T.sweep_line = sweep_line_pairs if rule == "pairs" else _CURRENT  # plan_sweep looks it up at each plan
    if table == "corners":
        spec = load_dirt_spec(REPO / "tests" / "data" / "layouts" / "corners.json")
        if index:
            spec = jittered(spec, np.random.default_rng(index), 0.005)
    else:
        spec = sample_lentils(np.random.default_rng(index), layout="groups")
    scenario = load_scenario("default")
    estimator, uses_dirt = make_estimator("truth", "sweep", scenario, 1)
    m = simulate_episode(scenario, spec, estimator, uses_dirt, load_models(), passes=3, seed=1, progress=False,
                         video=False, replay=False)
    return {"rule": rule, "table": table, "index": index, "lentils": len(spec.lentils), "status": m["status"],
            "groups": int(np.bincount(T.lentil_groups(spec.lentils)).size),
            "in_bin": [p["lentils_in_bin_fraction"] for p in m["passes"]]}


def _seeds(text: str) -> list[int]:
    """"9000-9005" or "9011,9021" (or both, comma-separated)."""
    seeds = []
    for part in text.split(","):
        a, _, b = part.partition("-")
        seeds += range(int(a), int(b or a) + 1)
    return seeds


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rule", action="append", choices=("current", "pairs"), default=None)
    ap.add_argument("--copies", type=int, default=6, help="corners: the layout and jittered copies")
    ap.add_argument("--groups-seeds", default="9011,9021,9053,9089",
                    help="sampler seeds of small-group tables, A-B or a comma list (default: the four of 9000-9099 "
                         "whose first plan the rules choose differently)")
    ap.add_argument("--tables", default="corners,groups", help="which tables: corners, groups or both")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args(argv)
    rules = args.rule or ["current", "pairs"]
    tables = args.tables.split(",")
    jobs = [(r, "corners", k) for r in rules for k in range(args.copies)] if "corners" in tables else []
    jobs += [(r, "groups", s) for r in rules for s in _seeds(args.groups_seeds)] if "groups" in tables else []
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(run, *zip(*jobs)))
    print("| rule | table | copy or seed | lentils | groups | in the bin after pass 1 / 2 / 3 | status |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        bins = " / ".join(f"{100 * b:.0f} %" for b in r["in_bin"]) or "—"
        print(f"| {r['rule']} | {r['table']} | {r['index']} | {r['lentils']} | {r['groups']} | {bins} | {r['status'][:40]} |")
    print()
    for rule, table in itertools.product(rules, ("corners", "groups")):
        last = [r["in_bin"][-1] if r["in_bin"] else 0.0 for r in rows if r["rule"] == rule and r["table"] == table]
        if last:
            print(f"{rule}, {table}: mean {100 * sum(last) / len(last):.0f} %, lowest {100 * min(last):.0f} %, "
                  f"{sum(b >= 0.9 for b in last)} of {len(last)} at 90 % or more")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

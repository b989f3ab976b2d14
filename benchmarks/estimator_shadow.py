"""The CNN's frames on the tables an episode really shows it, against the teacher's for the same tables.

    .venv/bin/python benchmarks/estimator_shadow.py --seeds 16,31,42 [--task sweep] [--ckpt CKPT]
        [--redraws 8] [--workers 2] [--out runs/shadow]
    .venv/bin/python benchmarks/estimator_shadow.py --score runs/shadow --ckpt A --ckpt B

Each seed runs a cnn episode (3 passes, default scenario, shipped TP-GMMs) whose estimator is a shadow:
the CNN reads each look and drives the arm, as in a campaign's cnn condition, while the teacher plans
for the dirt left on the table at that look (what `--frames truth` would have done there). The test
set's figures (models/estimator/README.md) are on generated tables; these are on the tables the
closed loop leaves. Per look: the lentils on the table (sweeps), the CNN's task, and the position and
angle error of the CNN's three frames against one seeded teacher plan (as the test set's labels) and
against the closest of `--redraws` plans (the teacher's random choices redrawn: the floor of what an
image can tell). Writes `<out>/seed<S>_look<k>.png`, the look with the CNN's frames (large circles,
joined in yellow) and the teacher's first plan (small circles, its path in magenta); `…_raw.png`, the
look as the estimator got it; and `….json`, the lentils on the table, the CNN's and the teacher's frames.
Prints Markdown. ~60 s an episode.

`--score DIR` reads those looks back and scores each `--ckpt` on them (task, and frames against the
recorded teacher plans) in seconds: the closed loop's own tables as a test set. They are the tables the
driving checkpoint's own passes left, on the machine that ran them (a sweep's last digits differ
between CPUs, README).
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from icub_drake.campaign.seeds import parse_seeds



def frame_errors(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """Mean position (m) and wrapped angle (rad) error between frames (3, 3) rows (x, y, θ)."""
    from icub_drake.learning.metrics import frame_errors as per_frame

    pos, ang = per_frame(a, b)
    return float(pos.mean()), float(ang.mean())


class Shadow:
    """Estimator callable (image, remaining dirt) → (task, frames): the CNN's answer; the teacher's plans
    for the same dirt are recorded beside it (the teacher never drives)."""

    def __init__(self, cnn, table_z: float, seed: int, redraws: int):
        self.cnn, self.table_z, self.redraws = cnn, table_z, redraws
        self.rng = np.random.default_rng(seed)
        self.looks: list[dict] = []

    def __call__(self, rgb, dirt):
        from icub_drake.truth_frames import teacher_frames

        task, frames = self.cnn(rgb)
        plans = []
        for _ in range(self.redraws if dirt is not None else 0):  # None: nothing left on the table
            try:
                plans.append(teacher_frames(dirt, self.table_z, self.rng))
            except ValueError:  # nothing reachable left: the teacher has no plan
                break
        lentils = None if dirt is None or dirt.lentils is None else np.array(dirt.lentils)
        n = 0 if dirt is None else len(lentils) if lentils is not None else "—"  # a wipe's ink has no count
        self.looks.append({"rgb": np.array(rgb), "task": task, "frames": np.array(frames), "plans": plans, "n": n,
                           "lentils": lentils})
        return task, frames


def episode(seed: int, task: str, ckpt: str, redraws: int, out: str) -> tuple[int, list[dict], dict]:
    import warnings

    warnings.simplefilter("ignore")
    from icub_drake.config import load_scenario
    from icub_drake.demonstrations.overlay import draw_overlay
    from icub_drake.dirt.sampling import sample_dirt
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import load_models, simulate_episode

    scenario = load_scenario("default")
    models = load_models()
    cnn, _ = make_estimator("cnn", task, scenario, seed, checkpoint=ckpt, task_per_look=True)  # the network's own readings
    shadow = Shadow(cnn, scenario.table.xyz[2], seed, redraws)
    spec = sample_dirt(np.random.default_rng(seed), task)
    metrics = simulate_episode(scenario, spec, shadow, True, models, passes=3, seed=seed, video=False,
                               replay=False, progress=False)
    rows = []
    for k, look in enumerate(shadow.looks, 1):
        row = {"seed": seed, "look": k, "n": look["n"], "task": look["task"], "plans": len(look["plans"])}
        if look["plans"]:
            one = frame_errors(look["frames"], look["plans"][0][0])
            best = min((frame_errors(look["frames"], p) for p, _ in look["plans"]), key=lambda e: e[0])
            row.update(pos_one=one[0], ang_one=one[1], pos_best=best[0], ang_best=best[1])
        if k <= len(metrics["passes"]):
            row["in_bin_after"] = metrics["passes"][k - 1].get("lentils_in_bin_fraction")
        rows.append(row)
        if out:
            import cv2

            # The CNN's frames joined by a line (its GMR path is in the episode's pass_<k>.png).
            image = draw_overlay(look["rgb"], look["frames"], look["frames"][:, :2], scenario)
            if look["plans"]:
                frames_t, X_t = look["plans"][0]
                image = draw_overlay(image, frames_t, X_t[:, 1:3], scenario, radius=3)
                # The teacher's path in magenta, over the yellow one draw_overlay gives every path.
                from icub_drake.demonstrations.overlay import table_to_pixels

                uv = table_to_pixels(X_t[:, 1:3], scenario)
                pts = np.round(uv[np.all(np.isfinite(uv), axis=1)]).astype(np.int32).reshape(-1, 1, 2)
                cv2.polylines(image, [pts], False, (255, 0, 255), 1, cv2.LINE_AA)
            stem = Path(out) / f"seed{seed}_look{k}"
            write_png(stem.with_suffix(".png"), cv2.resize(image, None, fx=2, fy=2, interpolation=cv2.INTER_NEAREST))
            # The look itself and what lay on the table: a closed-loop test case any checkpoint can be
            # scored on against the teacher's plans, without running the episode again.
            write_png(stem.with_name(stem.name + "_raw.png"), look["rgb"])
            record = {"seed": seed, "look": k, "task": task, "cnn_task": look["task"],
                      "cnn_frames": look["frames"].round(5).tolist(),
                      "teacher_frames": [p.round(5).tolist() for p, _ in look["plans"]],
                      "lentils": None if look["lentils"] is None else look["lentils"].round(6).tolist()}
            tmp = stem.with_name(f".{stem.name}.json.tmp")
            tmp.write_text(json.dumps(record))
            tmp.replace(stem.with_suffix(".json"))
    return seed, rows, {"status": metrics["status"]}


def write_png(path: Path, rgb: np.ndarray) -> None:
    """rgb (H, W, 3) uint8 to `path`, through a temporary file."""
    import cv2

    tmp = path.with_name(f".{path.name}.tmp.png")
    cv2.imwrite(str(tmp), cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2BGR))
    tmp.replace(path)


def score(folder: Path, ckpts: list[str]) -> None:
    """Print, per checkpoint, its task accuracy and frame errors on the looks recorded in `folder`."""
    import cv2

    from icub_drake.dirt.partial import SLIDE_END_Y_MAX as REACH_Y  # the teacher's reach along the table's edge
    from icub_drake.perception.estimator import load_estimator

    records = sorted(folder.glob("seed*_look*.json"))
    looks = [json.loads(p.read_text()) for p in records]
    images = [cv2.cvtColor(cv2.imread(str(p.with_name(p.stem + "_raw.png"))), cv2.COLOR_BGR2RGB) for p in records]
    if not looks:
        raise SystemExit(f"--score: no seed*_look*.json in {folder} (write them with --seeds … --out {folder})")
    later = [lk for lk in looks if lk["look"] > 1]
    on_table = np.concatenate([np.reshape(lk["lentils"] or [], (-1, 2)) for lk in later]) if later else np.zeros((0, 2))
    print(f"{len(looks)} looks from {folder}; at the {len(later)} later ones {len(on_table)} lentils on the table, "
          f"{int((on_table[:, 1] > REACH_Y).sum())} of them past y = {REACH_Y} (where the teacher's slide stops: "
          f"out of reach; in {sum(1 for lk in later if lk['lentils'] and min(y for _, y in lk['lentils']) > REACH_Y)} "
          f"looks all of them)\n")
    print("| checkpoint | task right, look 1 / later looks | position error, look 1: one plan / closest (cm) "
          "| later looks read right: position one / closest (cm) | angle, one plan: look 1 / later (rad) |")
    print("|---|---|---|---|---|")
    for ckpt in ckpts:
        estimator = load_estimator(ckpt, num_threads=1)
        right = {True: 0, False: 0}
        errs = {True: [], False: []}  # first look or not -> (position one, closest, angle one)
        for look, rgb in zip(looks, images):
            task, frames = estimator(rgb)
            first = look["look"] == 1
            right[first] += task == look["task"]
            plans = [np.array(f) for f in look["teacher_frames"]]
            if not plans or task != look["task"]:
                continue
            one = frame_errors(frames, plans[0])
            best = min((frame_errors(frames, f) for f in plans), key=lambda e: e[0])
            errs[first].append((one[0], best[0], one[1]))

        def cm(rows, i):
            return f"{100 * np.mean([r[i] for r in rows]):.1f}" if rows else "—"

        def rad(rows):
            return f"{np.mean([r[2] for r in rows]):.2f}" if rows else "—"

        n_first = sum(lk["look"] == 1 for lk in looks)
        print(f"| {ckpt} | {right[True]} of {n_first} / {right[False]} of {len(looks) - n_first} "
              f"| {cm(errs[True], 0)} / {cm(errs[True], 1)} | {cm(errs[False], 0)} / {cm(errs[False], 1)} ({len(errs[False])}) "
              f"| {rad(errs[True])} / {rad(errs[False])} |")


def main(argv=None) -> int:
    from icub_drake.simulate import DEFAULT_CHECKPOINT

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=parse_seeds, default="16,31,42")
    ap.add_argument("--task", choices=("wipe", "sweep"), default="sweep")
    ap.add_argument("--ckpt", action="append", help="checkpoint (default: the shipped one); with --score, repeatable")
    ap.add_argument("--score", type=Path, help="score --ckpt on the looks recorded in this folder, run nothing")
    ap.add_argument("--redraws", type=int, default=8)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="runs/shadow", help="folder for the look images ('' for none)")
    args = ap.parse_args(argv)
    ckpts = args.ckpt or [str(DEFAULT_CHECKPOINT)]
    for ckpt in ckpts:
        if not Path(ckpt).is_file():
            raise SystemExit(f"--ckpt: no file {ckpt}")
    if args.score is not None:
        score(args.score, ckpts)
        return 0
    if len(ckpts) > 1:
        raise SystemExit(f"--ckpt: one checkpoint drives the episodes, got {len(ckpts)} (several are for --score)")
    if args.redraws < 1:
        raise SystemExit(f"--redraws: expected at least 1, got {args.redraws}")
    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)
    seeds = args.seeds
    rows = []
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        futures = [pool.submit(episode, s, args.task, ckpts[0], args.redraws, args.out) for s in seeds]
        for seed, f in zip(seeds, futures):
            try:
                seed, r, info = f.result()
            except Exception as exc:  # noqa: BLE001 - one broken episode must not lose the others' looks
                print(f"seed {seed}: failed ({type(exc).__name__}: {exc})", file=sys.stderr, flush=True)
                continue
            print(f"seed {seed}: {info['status']}, {len(r)} looks", file=sys.stderr, flush=True)
            rows += r

    cmd = "benchmarks/estimator_shadow.py " + " ".join(argv if argv is not None else sys.argv[1:])
    print(f"`.venv/bin/python {cmd}` — {platform.platform()}, Python {platform.python_version()}, "
          f"{os.cpu_count()} cores, {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC\n")
    print("| seed | look | on the table | CNN's task | position error, one plan / best of redraws (cm) "
          "| angle error, one / best (rad) | in the bin after the pass |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        err = (f"{100 * r['pos_one']:.1f} / {100 * r['pos_best']:.1f} | {r['ang_one']:.2f} / {r['ang_best']:.2f}"
               if "pos_one" in r else "no teacher plan | —")
        fraction = f"{100 * r['in_bin_after']:.0f} %" if r.get("in_bin_after") is not None else "—"
        print(f"| {r['seed']} | {r['look']} | {r['n']} | {r['task']} | {err} | {fraction} |")
    for k in (1, 2, 3):
        sel = [r for r in rows if r["look"] == k and "pos_one" in r and r["task"] == args.task]
        if sel:
            print(f"\nLook {k}, read {args.task} ({len(sel)}): position error {100 * np.mean([r['pos_one'] for r in sel]):.1f} cm "
                  f"against one plan, {100 * np.mean([r['pos_best'] for r in sel]):.1f} cm against the closest; "
                  f"angle {np.mean([r['ang_one'] for r in sel]):.2f} / {np.mean([r['ang_best'] for r in sel]):.2f} rad.",
                  end="")
    print()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

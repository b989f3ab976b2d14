"""The shipped estimator (models/estimator/) on images these tests render: EyeView + sampled dirt, labelled
by the scripted teacher's plan (`devdata`). Tolerances (stated in models/estimator/README.md): every task
right; every frame of a sweep of lentils in clusters or a line within 3 cm; every frame within 10 cm;
mean position error over the set ≤ 3 cm (see models/estimator/README.md for the figures when shipped).
Strays, small groups and two clusters apart are outside the 3 cm bound: which of them the teacher's
stroke takes first turns on a few lentils more or less in a swath, so a network reads either choice
or between them (4–7 cm on the set below, a stroke that still sweeps what it crosses). A wipe's frames
get the looser bound: the intermediate frame lies where the middle stroke is at mid-time, which the
demonstrator's speed changes move by a centimetre or two, and a wipe along x may be read from either
end."""

from pathlib import Path

import numpy as np
import pytest

from icub_drake.learning.metrics import frame_errors

from devdata import TASKS, dev_draw, dev_sample  # tests/perception is on sys.path (pytest prepend mode)

SHIPPED = Path(__file__).resolve().parents[2] / "models" / "estimator" / "default.safetensors"


@pytest.fixture(scope="module")
def rendered():
    from icub_drake.eye_view import EyeView

    view = EyeView()
    layouts = [dev_draw(i, 20261212, view.scenario.table.xyz[2])[0].meta.get("layout") for i in range(8)]
    return [(*dev_sample(view, i, seed=20261212), layout) for i, layout in enumerate(layouts)]


def test_shipped_estimator_gets_task_and_frames(rendered):
    from icub_drake.perception import load_estimator

    est = load_estimator(SHIPPED)
    assert est.arch.name == "default" and SHIPPED.stat().st_size <= 20e6
    pos_errs, ang_errs = [], []
    for image, task, frames, _, layout in rendered:
        pred_task, pred = est(image)
        assert pred_task == TASKS[task]
        pos, ang = frame_errors(pred, frames)
        if TASKS[task] == "wipe":
            # A wipe starts at the scribble's end on the robot's left; for a scribble along x the two ends
            # lie at nearly the same y, the image barely tells which is which, and a wipe there, back and
            # there again covers the same ink either way: its frames are scored in the nearer order, and
            # its headings as lines (a wipe read backwards points the other way along the same line).
            pos, ang = min((pos, ang), frame_errors(pred[::-1], frames), key=lambda e: np.mean(e[0]))
            ang = np.minimum(ang, np.pi - ang)
        pos_errs.append(pos)
        ang_errs.append(ang)
        if TASKS[task] == "sweep" and layout in ("clusters", "line"):
            assert pos.max() <= 0.03, (pred.round(3).tolist(), frames.round(3).tolist())
        assert pos.max() <= 0.10, (pred.round(3).tolist(), frames.round(3).tolist())
    print(f"mean position error {np.mean(pos_errs):.4f} m, angle error {np.mean(ang_errs):.3f} rad")
    # The shipped network: 0.0176 m and 0.23 rad on these eight (its test split: 0.0215 m, 0.340 rad).
    assert np.mean(pos_errs) <= 0.022, np.round(pos_errs, 3).tolist()
    assert np.mean(ang_errs) <= 0.4, np.round(ang_errs, 2).tolist()
    assert (SHIPPED.parent / "tpgmm.npz").exists()


def test_faint_partly_wiped_scribbles_are_still_read_as_wipe():
    # What the eye sees before passes 2 and 3. The first network trained with partly cleaned tables
    # (faded only to 35 %) called every scribble faded to 15 % "sweep", so late passes swept. The shipped
    # one reads 55 of 60 such probes as "wipe" (amount 0.1-0.3, 5-100 % of the strokes, seeds 500-511;
    # v5 60, the misses at 10-20 % ink and 5-30 % of the strokes); here 12 of them, allowing one miss.
    from icub_drake.dirt.sampling import sample_dirt
    from icub_drake.dirt.spec import DirtSpec, Scribble
    from icub_drake.eye_view import EyeView
    from icub_drake.perception import load_estimator

    est, view = load_estimator(SHIPPED), EyeView()
    calls = []
    for amount, keep in ((0.15, 1.0), (0.15, 0.1), (0.3, 0.3)):
        for seed in (500, 501, 502, 503):
            scribble = sample_dirt(np.random.default_rng(seed), "wipe").scribble
            strokes = tuple(s[: max(2, int(len(s) * keep))] for s in scribble.strokes)
            task, _ = est(view.render(DirtSpec("wipe", scribble=Scribble(strokes, 0.006, amount))))
            calls.append((task, seed, amount, keep))
    assert sum(c[0] == "wipe" for c in calls) >= len(calls) - 1, [c for c in calls if c[0] != "wipe"]


def test_lentils_piled_along_the_edge_are_read_as_sweep():
    # What a sweep pass leaves before passes 2 and 3: the lentils it did not get into the bin, in a line
    # along the table's edge. The v2 network called 48 of 48 such piles "wipe" (it had seen only lentils
    # taken out of bands where they lay); v4's called 6 of 12 piles of 3 "sweep" and 3 of 12 piles of 3
    # past a slide's end (where a good pass leaves them); v5's 12 of 12 and 11 of 12, the shipped one
    # 12 and 12 (benchmarks/estimator_edge_piles.py). Here the first 8 seeds of those and of the piles of 24.
    import importlib.util

    from icub_drake.eye_view import EyeView
    from icub_drake.perception import load_estimator

    spec = importlib.util.spec_from_file_location("edge_piles", SHIPPED.parents[2] / "benchmarks" / "estimator_edge_piles.py")
    probes = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(probes)
    est, view = load_estimator(SHIPPED), EyeView()
    def calls(n, y_range):
        return [(est(view.render(probes.edge_pile(np.random.default_rng(seed), n, False, y_range)))[0], seed)
                for seed in range(600, 608)]

    for n in (24, 3):
        anywhere = calls(n, probes.ANYWHERE)
        assert all(c[0] == "sweep" for c in anywhere), (n, [c for c in anywhere if c[0] != "sweep"])
    past_slide = calls(3, probes.PAST_SLIDE)
    assert sum(c[0] == "sweep" for c in past_slide) >= 7, [c for c in past_slide if c[0] != "sweep"]


WHOLE_TABLE = SHIPPED.parent / "whole_table.safetensors"


def test_the_whole_table_network_reads_the_stumps_a_scribble_across_the_middle_leaves():
    # A scribble across the middle is cut at y = 0 into a stump per arm, often inside |y| < 0.03 where the
    # right arm's data set never put ink: v14 (default.safetensors) reads such halves at 4.7-6.0 cm through
    # the arm views (benchmarks/arm_views.md), the whole table's network at 2.3-2.7 cm
    # (benchmarks/arm_views_whole_table.md). Ten tables, both halves each, the teacher's frames as truth: the
    # whole table's network 2.0 cm on these 17 halves, v14 4.8 cm.
    from icub_drake.config import default_checkpoint, load_scenario
    from icub_drake.dirt.whole_table import mirror_spec, sample_whole_table, split
    from icub_drake.eye_view import EyeView
    from icub_drake.perception import load_estimator
    from icub_drake.perception.canonical_view import CanonicalView
    from icub_drake.truth_frames import teacher_frames

    both = load_scenario("both_arms")
    assert default_checkpoint(both) == WHOLE_TABLE and default_checkpoint(load_scenario("default")) == SHIPPED
    est, eye = load_estimator(WHOLE_TABLE), EyeView(both)
    views = {side: CanonicalView.of(both, side=side) for side in ("right", "left")}
    errors = []
    for seed in range(9100, 9110):
        spec = sample_whole_table(np.random.default_rng(seed), "wipe", "middle")
        image = eye.render(spec)
        for side, half in split(spec).items():
            if half is None:  # the scribble stayed on the other side
                continue
            own = half if side == "right" else mirror_spec(half)
            truth, _ = teacher_frames(own, both.table.xyz[2], np.random.default_rng(seed))
            task, frames = est(views[side](image))
            assert task == "wipe", (seed, side)
            errors.append(frame_errors(frames, truth)[0].mean())
    print(f"middle stumps: mean position error {np.mean(errors):.4f} m over {len(errors)} halves")
    assert np.mean(errors) <= 0.035, np.round(errors, 3).tolist()

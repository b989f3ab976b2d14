"""The scripted teacher (pure numpy): plans stay reachable, cover the scribble, sweeps end at the edge."""

import functools

import numpy as np
import pytest

from icub_drake.demonstrations.teacher import (
    PHASES, SWEEP_END_X, YAW_RANGE, Teacher, covered_fraction, reachable, sponge_reach, sweep_lane)
from icub_drake.dirt.sampling import sample_dirt
from icub_drake.dirt.spec import DirtSpec, Scribble

Z = -0.03


@functools.lru_cache(maxsize=None)
def _plans(task, n=60):
    teacher = Teacher(Z)
    out = []
    for seed in range(n):
        rng = np.random.default_rng(seed)
        spec = sample_dirt(rng, task)
        try:
            out.append((spec, teacher.plan(spec, rng)))
        except ValueError as exc:
            assert "reachable" in str(exc)  # the only way a plan is refused
    assert len(out) >= 0.8 * n
    return out


@pytest.mark.parametrize("task", ["wipe", "sweep"])
def test_plans_stay_in_the_reachable_workspace(task):
    for _, plan in _plans(task):
        _, p, phase, _ = plan.sample(0.02)
        assert reachable(p, Z).all()
        assert p[:, 2].min() >= Z - 1e-9
        assert phase[0] == PHASES["descend"] and phase[-1] == PHASES["lift"]
        assert np.isclose(p[0, 2], Z + 0.03) and np.isclose(p[-1, 2], Z + 0.03)


def test_wipes_cover_the_scribble_for_any_yaw_the_arm_takes():
    fractions = []
    for spec, plan in _plans("wipe"):
        _, p, _, _ = plan.sample(0.02)
        flat = p[:, 2] - Z <= 1e-3
        fractions.append(min(covered_fraction(spec.points(), p[:, :2], yaw, flat) for yaw in (0.0, *YAW_RANGE)))
    fractions = np.array(fractions)
    assert np.median(fractions) == 1.0
    assert np.mean(fractions >= 0.95) >= 0.95


def test_sweeps_end_with_the_sponge_edge_at_the_table_edge_and_slide_along_it():
    slides = []
    for spec, plan in _plans("sweep"):
        strokes = [s for s in plan.segments if s.kind == "stroke"]
        for s in strokes:
            assert SWEEP_END_X - 0.0041 <= s.end[0] <= SWEEP_END_X + 1e-9
        if len(strokes) == 2:  # to the edge, then along it towards +y
            slides.append(strokes[1].end[1] - strokes[0].end[1])
            assert plan.params["slide_m"] == pytest.approx(slides[-1])
        else:
            assert len(strokes) == 1 and plan.params["slide_m"] == 0.0
        start = strokes[0].shape(np.zeros(1))[0]
        # Starts behind the lentils (farther from the robot) unless the arm cannot reach farther.
        assert start[0] < spec.points()[:, 0].min() or start[0] <= -0.284
    assert len(slides) >= len(_plans("sweep")) // 2 and 0.01 <= min(slides) and max(slides) <= 0.05 + 1e-9


def test_human_variability_within_bounds_and_decisions_fixed_by_the_dirt():
    plans = _plans("wipe")
    dev = np.array([p.params["start_deviation"] for _, p in plans])
    assert 0.08 < dev.std() and np.abs(dev).max() <= np.deg2rad(15) + 1e-9  # radians: varies, within ±15°
    assert all(p.params["n_strokes"] % 2 == 1 for _, p in plans)  # there, back, there: ends at the far end
    v = np.array([p.params["v_mean"] for _, p in plans])
    assert 0.07 <= v.min() and v.max() <= 0.14
    # Redrawing the teacher's random choices for the same dirt moves the frames by millimetres, and never
    # swaps where a wipe starts and ends (the first data set's teacher flipped a coin for it).
    for seed in range(6):
        spec = sample_dirt(np.random.default_rng(seed), "wipe")
        firsts = []
        for k in range(6):
            try:
                firsts.append(Teacher(Z).plan(spec, np.random.default_rng(100 + k)).approach[:2])
            except ValueError:  # a draw that leaves the reachable region (the data set draws again)
                pass
        assert len(firsts) >= 3 and np.ptp(np.array(firsts), axis=0).max() < 0.03


def test_a_sweep_takes_the_lane_with_most_lentils_in_one_stroke():
    assert sweep_lane([0.10, 0.11, 0.12], 0.05) == pytest.approx(0.11, abs=1e-3)
    assert sweep_lane([0.00, 0.01, 0.30, 0.31, 0.32], 0.05) == pytest.approx(0.31, abs=1e-3)
    lentils = np.array([[-0.23, 0.05], [-0.235, 0.06], [-0.22, 0.07], [-0.23, 0.22]])
    plan = Teacher(Z).plan(DirtSpec("sweep", lentils=lentils), np.random.default_rng(0))
    stroke = [s for s in plan.segments if s.kind == "stroke"][0]
    assert plan.params["lentils_in_lane"] == 3 and abs(stroke.end[1] - 0.06) < 0.02


def test_same_rng_same_plan_and_speed_scale_slows():
    spec = sample_dirt(np.random.default_rng(3), "wipe")
    a = Teacher(Z).plan(spec, np.random.default_rng(1))
    b = Teacher(Z).plan(spec, np.random.default_rng(1))
    slow = Teacher(Z, speed_scale=0.5).plan(spec, np.random.default_rng(1))
    assert np.array_equal(a.sample(0.02)[1], b.sample(0.02)[1])
    assert slow.duration == pytest.approx(2 * a.duration, rel=0.02)


def test_reach_and_coverage_geometry():
    assert sponge_reach([1.0, 0.0]) == pytest.approx(0.025, abs=1e-6)  # 5 cm side along x at yaw 0
    spec = DirtSpec("wipe", scribble=Scribble((np.array([[-0.23, 0.10], [-0.23, 0.20]]),)))
    assert covered_fraction(spec.points(), [[-0.23, 0.10]], 0.0) == pytest.approx(0.5, abs=0.05)
    assert not reachable([[-0.17, 0.10, Z]], Z)[0] and reachable([[-0.2, 0.10, Z]], Z)[0]
    assert not reachable([[-0.19, 0.10, Z + 0.03]], Z)[0]  # lifted near the robot: out of reach
    with pytest.raises(ValueError, match="expected 'wipe' or 'sweep'"):
        Teacher(Z).plan(DirtSpec("mop"), np.random.default_rng(0))

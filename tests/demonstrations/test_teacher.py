"""The scripted teacher (pure numpy): plans stay reachable, cover the scribble, sweeps end at the edge."""

import functools

import numpy as np
import pytest

from icub_drake.demonstrations.teacher import (
    DROP_Y, DROP_YS, FAR_RIGHT_DROP_Y, PHASES, TABLE_EDGE_X, YAW_RANGE, Teacher, covered_fraction, edge_reach_x,
    lentil_groups, reachable, sponge_reach, sweep_line, target_group)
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


def test_sweeps_carry_the_lentils_over_the_edge_where_the_arm_reaches_past_it():
    headings = []
    for spec, plan in _plans("sweep"):
        (stroke,) = [s for s in plan.segments if s.kind == "stroke"]
        end = stroke.end
        # One stroke to the edge on the right, where the sponge's centre passes over the table's edge.
        assert DROP_Y[0] - 0.012 <= end[1] <= DROP_Y[1] + 0.012
        assert edge_reach_x(end[1]) - 0.0041 <= end[0] <= edge_reach_x(end[1]) + 1e-9 and end[0] > TABLE_EDGE_X - 0.003
        start = stroke.shape(np.zeros(1))[0]
        # Starts behind the lentils (farther from the robot along the stroke) unless the arm cannot reach farther.
        u = np.array([np.cos(plan.params["heading"]), np.sin(plan.params["heading"])])
        in_lane = sweep_line(spec.points())[3]
        assert (start[:2] - end[:2]) @ u < ((spec.points()[in_lane] - end[:2]) @ u).min() or start[0] <= -0.284
        headings.append(plan.params["heading"])
    # Diagonally towards the robot's right, the sponge's long side across the stroke; straighter or steeper
    # only where that carries more lentils (the far right corner, the front on the left).
    headings = np.array(headings)
    assert 0.0 <= headings.min() and headings.max() <= np.deg2rad(85) + 1e-9
    inside = (headings >= np.deg2rad(20) - 1e-9) & (headings <= np.deg2rad(65) + 1e-9)
    assert inside.mean() >= 0.8 and headings[inside].max() > np.deg2rad(40)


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


def test_a_sweep_takes_the_stroke_that_carries_most_lentils_over_the_edge():
    # A group on the left and a single lentil on the right: the stroke runs diagonally through the group.
    lentils = np.array([[-0.23, 0.05], [-0.235, 0.06], [-0.22, 0.07], [-0.25, 0.24]])
    drop, heading, half, in_lane = sweep_line(lentils)
    assert in_lane.tolist() == [True, True, True, False] and np.deg2rad(30) < heading < np.deg2rad(65)
    assert drop[0] == pytest.approx(edge_reach_x(drop[1])) and DROP_Y[0] <= drop[1] <= DROP_Y[1]
    # A group on the right: as straight towards the robot as the stroke may go.
    _, heading, _, in_lane = sweep_line(np.array([[-0.24, 0.21], [-0.25, 0.22], [-0.23, 0.215]]))
    assert in_lane.all() and heading < np.deg2rad(30)
    plan = Teacher(Z).plan(DirtSpec("sweep", lentils=lentils), np.random.default_rng(0))
    assert plan.params["lentils_in_lane"] == 3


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
    assert reachable([[-0.145, 0.21, Z]], Z)[0]  # on the right the sponge reaches past the table's edge
    assert not reachable([[-0.19, 0.10, Z + 0.03]], Z)[0]  # lifted near the robot: out of reach
    with pytest.raises(ValueError, match="expected 'wipe' or 'sweep'"):
        Teacher(Z).plan(DirtSpec("mop"), np.random.default_rng(0))


def test_separate_groups_of_lentils_are_swept_leftmost_first():
    rng = np.random.default_rng(0)
    left = np.c_[rng.normal(-0.23, 0.008, 10), rng.normal(0.07, 0.008, 10)]
    right = np.c_[rng.normal(-0.23, 0.008, 12), rng.normal(0.21, 0.008, 12)]
    lentils = np.r_[right, left]
    # The right group holds more, but the left one is taken first: a count would turn on a lentil or two.
    assert target_group(lentils).tolist() == [False] * 12 + [True] * 10
    assert sweep_line(lentils)[3][12:].all()
    assert lentil_groups(lentils).max() == 1
    # A single lentil or a small share is not a group to aim at: the stroke still carries the most.
    assert target_group(np.r_[left, [[-0.25, 0.24]]]).all()


def test_lentils_at_the_front_on_the_left_get_a_stroke_along_the_edge():
    lentils = np.array([[-0.183, 0.059], [-0.163, 0.087], [-0.182, 0.075], [-0.172, 0.053], [-0.174, 0.081],
                        [-0.165, 0.116], [-0.177, 0.092], [-0.166, 0.063]])
    drop, heading, _, in_lane = sweep_line(lentils)
    assert in_lane.all() and np.deg2rad(65) < heading <= np.deg2rad(85) + 1e-9
    # Where a stroke at 20–65° holds as many, it is taken: the steep ones only where they carry more.
    _, heading, _, _ = sweep_line(lentils + [-0.06, 0.0])
    assert heading <= np.deg2rad(65) + 1e-9


def test_lentils_slid_past_the_usual_drop_points_are_taken_at_the_arms_last_reach():
    slid = np.array([[-0.166, 0.299], [-0.229, 0.285], [-0.165, 0.294], [-0.232, 0.283]])
    drop, _, _, in_lane = sweep_line(slid)
    assert in_lane.all() and drop[1] == pytest.approx(DROP_YS[-1]) and DROP_YS[-1] == DROP_Y[1]
    plan = Teacher(Z).plan(DirtSpec("sweep", lentils=slid, meta={"partly_cleaned": True}), np.random.default_rng(0))
    assert plan.params["drop_y"] > 0.25


def test_a_group_in_the_far_right_corner_is_swept_to_the_drop_just_right_of_it():
    # The corners layout's far right group: behind it the arm cannot start, so the drop lies where the
    # sponge's right end does not slide a lentil past the bin.
    group = np.array([[-0.269, 0.243], [-0.264, 0.243], [-0.26, 0.249], [-0.265, 0.25], [-0.268, 0.231]])
    drop, _, _, in_lane = sweep_line(group)
    assert in_lane.all() and drop[1] == pytest.approx(FAR_RIGHT_DROP_Y) and DROP_Y[0] < FAR_RIGHT_DROP_Y < DROP_Y[1]
    # The same group 4 cm nearer the robot is out of that corner: one of the usual drops.
    assert sweep_line(group + [0.04, 0.0])[0][1] in DROP_YS
    plan = Teacher(Z).plan(DirtSpec("sweep", lentils=group), np.random.default_rng(0))
    assert abs(plan.params["drop_y"] - FAR_RIGHT_DROP_Y) < 0.015  # the drop's jitter: 3 mm s.d.

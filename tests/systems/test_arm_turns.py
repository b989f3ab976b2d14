"""Two arms' trajectory sources: the second leaves home after the smallest delay that keeps the two sponges
apart at every instant, at once where their paths keep apart, and reports its path and timeline in the
root frame (the left's mirrored back)."""

import numpy as np
import pytest

from icub_drake.learning.synthetic import make_wipe_demos
from icub_drake.learning.tp_gmm import TaskParameterizedGMM
from icub_drake.robot.ik import sponge_fk, sponge_ik
from icub_drake.robot.pass_plan import PassTiming
from icub_drake.station import build_station, sponge_face_frame
from icub_drake.systems.frame_estimator import pack_task_frames
from icub_drake.systems.tp_gmr_trajectory_source import (ARMS_CLEARANCE, TRACK_DT, TpGmrTrajectorySource,
                                                          clear_shift)

TABLE_Z = -0.03
TIMING = PassTiming(turns=2)
# Frames in each arm's own frame (the left arm's mirrored): on the right-arm side of the mirror.
NEAR = np.array([[-0.25, 0.05, 1.2], [-0.22, 0.08, 1.0], [-0.21, 0.12, 1.4]])  # both arms near the middle
FAR = NEAR + [0.0, 0.1, 0.0]  # 10 cm farther out


@pytest.fixture(scope="module")
def parts(scenario):
    station = build_station(scenario, camera=False)
    plant, face, joints = station.plant, sponge_face_frame(station), station.robot.arm_joints
    context = plant.CreateDefaultContext()
    wipe = TaskParameterizedGMM(n_components=5).fit(*make_wipe_demos(30, random_state=0, table_height=TABLE_Z))

    def source(**kwargs):
        return TpGmrTrajectorySource({"wipe": wipe, "sweep": wipe}, lambda p: sponge_ik(plant, context, face, joints, p),
                                     station.home_positions, TABLE_Z, {"wipe": 6.0, "sweep": 3.0},
                                     scenario.contact.sponge_hydroelastic_modulus, TIMING,
                                     fk=sponge_fk(plant, face, joints), **kwargs)

    return source


@pytest.fixture(scope="module")
def right(parts):
    return parts()


@pytest.fixture(scope="module")
def left(parts):
    return parts(after=True, mirrored=True)


def _frames(system, frames):
    context = system.CreateDefaultContext()
    system.GetInputPort("task_frames").FixValue(context, pack_task_frames("wipe", frames))
    return context


def _right(right, frames):
    """The right arm's timeline (n, 3) and busy time for `frames`."""
    context = _frames(right, frames)
    return (right.GetOutputPort("planned_track").Eval(context).reshape(-1, 3),
            right.GetOutputPort("busy_until").Eval(context)[0])


def _left(left, frames, other_track, busy_until):
    context = _frames(left, frames)
    left.GetInputPort("other_track").FixValue(context, np.asarray(other_track, float).ravel())
    left.GetInputPort("other_busy_until").FixValue(context, [busy_until])
    return left.plan(context), context


def _gap(a, b):
    return np.linalg.norm(a[:, :2] - b[:, :2], axis=1).min()


def test_the_left_path_and_timeline_are_reported_mirrored_into_the_root_frame(right, left):
    plan, context = _left(left, NEAR, *_right(right, FAR))
    path = left.GetOutputPort("planned_path").Eval(context).reshape(-1, 3)
    np.testing.assert_allclose(path, plan.path_W * [1, -1, 1])
    assert (path[:, 1] < 0).all()  # the left arm's side
    timeline = left.GetOutputPort("planned_track").Eval(context).reshape(-1, 3)
    k = int(round((plan.t_path + plan.t_lift) / 2 / TRACK_DT))  # mid-path: the Cartesian set-point
    np.testing.assert_allclose(timeline[k], plan.at(k * TRACK_DT).p_W * [1, -1, 1])


def test_a_timeline_follows_the_arm_between_home_and_table_in_steps_under_a_centimetre(right):
    timeline, busy = _right(right, NEAR)
    assert len(timeline) == round(TIMING.period / TRACK_DT) + 1
    step = np.linalg.norm(np.diff(timeline, axis=0), axis=1)
    assert step.max() < 0.01  # TRACK_DT's promise: samples this close miss no meeting by more than 1 cm
    home, table = timeline[0], timeline[int(round(busy / 2 / TRACK_DT))]
    assert home[2] > table[2] + 0.1 and home[1] > 0.2  # home is raised and to the arm's side


def test_paths_apart_clean_at_once(right, left):
    plan = _left(left, FAR, *_right(right, FAR))[0]
    assert plan.t_approach == TIMING.look


def test_paths_that_meet_wait_only_as_long_as_they_would_meet(right, left):
    other, busy = _right(right, NEAR)
    plan, context = _left(left, NEAR, other, busy)
    timeline = left.GetOutputPort("planned_track").Eval(context).reshape(-1, 3)
    assert TIMING.look < plan.t_approach < busy - 2.0  # later than at once, well before the right arm is home
    assert _gap(timeline, other) >= ARMS_CLEARANCE  # apart at every sample of the pass
    earlier = left.track(plan.waiting(-TRACK_DT))  # one sample sooner, they would meet
    assert _gap(earlier, other) < ARMS_CLEARANCE
    assert _gap(left.track(plan.waiting(TIMING.look - plan.t_approach)), other) < ARMS_CLEARANCE  # at once too
    assert plan.duration <= TIMING.period  # both turns fit the pass
    at_home = plan.at(plan.t_approach - 0.1)
    assert not at_home.cartesian and np.allclose(at_home.q, plan.q_home)


def test_infinite_clearance_waits_for_the_other_arm_home_and_none_goes_at_once(parts, right):
    other, busy = _right(right, NEAR)
    assert _left(parts(after=True, mirrored=True, clearance=np.inf), NEAR, other, busy)[0].t_approach == pytest.approx(busy)
    assert _left(parts(after=True, mirrored=True, clearance=0.0), NEAR, other, busy)[0].t_approach == TIMING.look


def test_the_shift_is_the_smallest_that_keeps_the_timelines_apart():
    other = np.c_[np.linspace(0.0, 1.0, 101), np.zeros(101)]  # along x at 1 cm per sample
    mine = np.c_[np.full(101, 0.5), np.linspace(-0.5, 0.5, 101)]  # across it at x = 0.5
    shift = clear_shift(mine, other, 0.2, latest=100)
    assert shift is not None and shift > 0
    for j, apart in ((shift, True), (shift - 1, False)):
        delayed = np.concatenate([np.repeat(mine[:1], j, axis=0), mine[:len(mine) - j]])
        assert (np.linalg.norm(delayed - other, axis=1).min() >= 0.2) == apart
    assert clear_shift(mine, other, 0.2, latest=shift - 1) is None
    assert clear_shift(mine, other, 0.0, latest=0) == 0


def test_a_source_timed_against_another_arm_needs_its_kinematics(scenario):
    with pytest.raises(ValueError, match=r"after=True needs fk"):
        TpGmrTrajectorySource({"wipe": None, "sweep": None}, None, np.zeros(7), TABLE_Z, {}, 1.0, TIMING, after=True)


def test_both_turns_fit_a_two_arm_period_and_one_turn_is_the_single_arms_period_to_the_bit():
    from icub_drake.campaign.episode import TIMINGS

    one = PassTiming()
    assert TIMING.period == pytest.approx(one.look + 2 * (one.period - one.look))
    for timing in TIMINGS.values():  # the passes of single-arm episodes start where they always did
        assert timing.period == timing.fixed + timing.max_path
    with pytest.raises(ValueError, match=r"turns = 0; expected a whole number of arms' turns, at least 1"):
        PassTiming(turns=0)

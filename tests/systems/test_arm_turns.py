"""Two arms' trajectory sources: the second waits for the first where their paths would meet, cleans at
once where they keep apart, and reports its path in the root frame (the left's mirrored back)."""

import numpy as np
import pytest

from icub_drake.learning.synthetic import make_wipe_demos
from icub_drake.learning.tp_gmm import TaskParameterizedGMM
from icub_drake.robot.ik import sponge_ik
from icub_drake.robot.pass_plan import PassTiming
from icub_drake.station import build_station, sponge_face_frame
from icub_drake.systems.frame_estimator import pack_task_frames
from icub_drake.systems.tp_gmr_trajectory_source import ARMS_CLEARANCE, N_PATH, TpGmrTrajectorySource

TABLE_Z = -0.03
TIMING = PassTiming(turns=2)
# The left arm's frames, in its own (mirrored) frame: the right-arm side of the mirror.
FRAMES = np.array([[-0.25, 0.08, 1.2], [-0.22, 0.13, 1.0], [-0.21, 0.19, 1.4]])


@pytest.fixture(scope="module")
def left(scenario):
    station = build_station(scenario, camera=False)
    plant, face, joints = station.plant, sponge_face_frame(station), station.robot.arm_joints
    context = plant.CreateDefaultContext()
    wipe = TaskParameterizedGMM(n_components=5).fit(*make_wipe_demos(30, random_state=0, table_height=TABLE_Z))
    return TpGmrTrajectorySource({"wipe": wipe, "sweep": wipe}, lambda p: sponge_ik(plant, context, face, joints, p),
                                 station.home_positions, TABLE_Z, {"wipe": 6.0, "sweep": 3.0},
                                 scenario.contact.sponge_hydroelastic_modulus, TIMING, after=True, mirrored=True)


def _plan(system, other_path, busy_until=9.0):
    context = system.CreateDefaultContext()
    system.GetInputPort("task_frames").FixValue(context, pack_task_frames("wipe", FRAMES))
    system.GetInputPort("other_path").FixValue(context, np.asarray(other_path, float).ravel())
    system.GetInputPort("other_busy_until").FixValue(context, [busy_until])
    return system.plan(context), context


def test_the_left_path_is_reported_mirrored_into_the_root_frame(left):
    plan, context = _plan(left, np.full((N_PATH, 3), np.nan))
    path = left.GetOutputPort("planned_path").Eval(context).reshape(-1, 3)
    np.testing.assert_allclose(path, plan.path_W * [1, -1, 1])
    assert (path[:, 1] < 0).all()  # the left arm's side


def test_paths_apart_clean_at_once_paths_that_meet_take_turns(left):
    own = _plan(left, np.full((N_PATH, 3), np.nan))[0].path_W * [1, -1, 1]  # where the left will wipe, root frame
    rests = _plan(left, np.full((N_PATH, 3), np.nan))[0]
    assert rests.t_approach == TIMING.look  # the other arm rests: go at once
    far = own * [1, -1, 1]  # the right arm wiping the mirror image: twice |y| apart, ≥ 16 cm here
    assert 2 * np.abs(own[:, 1]).min() >= ARMS_CLEARANCE
    assert _plan(left, far)[0].t_approach == TIMING.look
    near = own + [0.0, ARMS_CLEARANCE - 0.01, 0.0]  # the right arm's path 15 cm beside the left's
    plan = _plan(left, near, busy_until=9.0)[0]
    assert plan.t_approach == pytest.approx(9.0)  # leaves home when the right arm is back
    assert plan.duration <= TIMING.period  # both turns fit the pass
    at_home = plan.at(8.9)
    assert not at_home.cartesian and np.allclose(at_home.q, plan.q_home)


def test_both_turns_fit_a_two_arm_period_and_one_turn_is_the_single_arms_period_to_the_bit():
    from icub_drake.campaign.episode import TIMINGS

    one = PassTiming()
    assert TIMING.period == pytest.approx(one.look + 2 * (one.period - one.look))
    for timing in TIMINGS.values():  # the passes of single-arm episodes start where they always did
        assert timing.period == timing.fixed + timing.max_path
    with pytest.raises(ValueError, match=r"turns = 0; expected a whole number of arms' turns, at least 1"):
        PassTiming(turns=0)

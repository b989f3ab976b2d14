"""TpGmrTrajectorySource alone: fixed task frames in, the pass timeline out."""

import numpy as np
import pytest

from icub_drake.learning.synthetic import make_wipe_demos
from icub_drake.learning.tp_gmm import TaskParameterizedGMM
from icub_drake.robot.ik import sponge_ik
from icub_drake.robot.press_motion import sponge_compression
from icub_drake.station import build_station, sponge_face_frame
from icub_drake.systems.tp_gmr_trajectory_source import REACH, TpGmrTrajectorySource, clip_to_reach
from icub_drake.systems.frame_estimator import pack_task_frames

TABLE_Z = -0.03
FRAMES = np.array([[-0.25, 0.06, 1.2], [-0.22, 0.13, 1.0], [-0.21, 0.21, 1.4]])


@pytest.fixture(scope="module")
def source(scenario):
    station = build_station(scenario, camera=False)
    plant, face, joints = station.plant, sponge_face_frame(station), station.robot.arm_joints
    context = plant.CreateDefaultContext()
    wipe = TaskParameterizedGMM(n_components=5).fit(*make_wipe_demos(40, random_state=0, table_height=TABLE_Z))
    # A stand-in for sweeps: plain arcs, no zig-zag, so that the two tasks' paths differ.
    sweep = TaskParameterizedGMM(n_components=5).fit(
        *make_wipe_demos(40, random_state=1, table_height=TABLE_Z, amplitude=(0.0, 0.0)))
    system = TpGmrTrajectorySource(
        {"wipe": wipe, "sweep": sweep}, lambda p: sponge_ik(plant, context, face, joints, p),
        station.home_positions, TABLE_Z, {"wipe": 6.0, "sweep": 3.0}, scenario.contact.sponge_hydroelastic_modulus,
    )
    return system, station


def at(system, frames, t, task="wipe"):
    context = system.CreateDefaultContext()
    system.GetInputPort("task_frames").FixValue(context, pack_task_frames(task, frames))
    context.SetTime(t)
    return context


def test_pass_timeline_home_approach_contact_path_lift_home(source, scenario):
    system, station = source
    context = at(system, FRAMES, 0.0)
    plan = system.plan(context)
    timeline = [(0.1, 0.0, 0.0), (plan.t_descend - 0.5, 0.0, 0.0), (0.5 * (plan.t_path + plan.t_lift), 1.0, 6.0),
                (plan.t_home + 0.1, 0.0, 0.0)]
    for t, cartesian, press in timeline:
        context.SetTime(t)
        assert system.GetOutputPort("cartesian").Eval(context)[0] == cartesian, t
        assert system.GetOutputPort("press_force").Eval(context)[0] == pytest.approx(press), t
    context.SetTime(0.1)
    np.testing.assert_allclose(system.GetOutputPort("q_desired").Eval(context), station.home_positions)
    # On the path the face is sunk by the compression of the press: the contact height counts the sponge.
    context.SetTime(0.5 * (plan.t_path + plan.t_lift))
    z = system.GetOutputPort("X_WE_desired").Eval(context).translation()[2]
    assert z == pytest.approx(TABLE_Z - sponge_compression(6.0, scenario.contact.sponge_hydroelastic_modulus))
    # The pass fits its period, so the next one starts at home.
    assert plan.duration <= system.period


def test_path_is_the_gmr_reproduction_for_the_latched_frames(source):
    system, _ = source
    path = system.GetOutputPort("planned_path").Eval(at(system, FRAMES, 1.0)).reshape(200, 3)
    expected = system.path_for("wipe", FRAMES)
    np.testing.assert_allclose(path[:, :2], expected[:, :2], atol=1e-12)  # inside REACH: unclipped
    # It runs from the initial frame's side to the final frame's.
    d = lambda p, k: np.linalg.norm(p[:2] - FRAMES[k, :2])  # noqa: E731
    assert d(path[0], 0) < d(path[0], 2) and d(path[-1], 2) < d(path[-1], 0)
    # A different latched task uses the other model.
    other = system.GetOutputPort("planned_path").Eval(at(system, FRAMES, 1.0, task="sweep")).reshape(200, 3)
    np.testing.assert_allclose(other[:, :2], system.path_for("sweep", FRAMES)[:, :2], atol=1e-12)
    assert np.abs(other - path).max() > 0.005


def test_descent_is_vertical_and_reaches_the_table_through_the_path(source):
    system, _ = source
    context = at(system, FRAMES, 0.0)
    plan = system.plan(context)
    xy = []
    for t in np.linspace(plan.t_descend, plan.t_path, 20):
        context.SetTime(t)
        xy.append(system.GetOutputPort("X_WE_desired").Eval(context).translation()[:2])
    assert np.ptp(np.array(xy), axis=0).max() < 1e-9  # straight down, no sideways slide into contact


def test_unreachable_frames_are_clipped_with_a_warning(source):
    system, _ = source
    far = FRAMES.copy()
    far[0, :2] = [-0.45, -0.20]
    context = at(system, far, 1.0)
    with pytest.warns(RuntimeWarning, match="leave the reachable region"):
        path = system.GetOutputPort("planned_path").Eval(context).reshape(200, 3)
    assert REACH.contains(path[:, :2]).all()


def test_the_far_right_corner_is_cut_off():
    """Inside the REACH rectangle, but where the flat sponge cannot go: moved to y_bounds' edge."""
    corner = np.array([[-0.278, 0.25, 0.5], [-0.22, 0.25, 0.5], [-0.21, 0.10, 0.5]])
    clipped, moved = clip_to_reach(corner)
    assert moved and REACH.contains(clipped[:, :2]).all()
    assert clipped[0, 1] == pytest.approx(np.interp(-0.278, [-0.29, -0.27], [0.19, 0.23]))  # 0.214
    np.testing.assert_array_equal(clipped[1:], corner[1:])  # nearer the edge the rectangle's 0.26 holds
    np.testing.assert_array_equal(clipped[:, 2], corner[:, 2])


def test_a_clipped_plan_says_so(source):
    system, _ = source
    plan = system.plan(at(system, FRAMES, 1.0))
    assert not plan.clipped
    far = FRAMES.copy()
    far[2, :2] = [-0.278, 0.25]
    with pytest.warns(RuntimeWarning, match="leave the reachable region"):
        assert system.plan(at(system, far, 1.0)).clipped


def test_missing_task_model_is_named(scenario):
    with pytest.raises(ValueError, match="models lack a TP-GMM for task 'sweep'"):
        TpGmrTrajectorySource({"wipe": None}, None, np.zeros(7), TABLE_Z, {}, 1e4)


def test_a_path_lifted_off_the_table_releases_the_press(source, scenario):
    """A sweep's demonstrated lift-off: the face rises with the path and the press fades out."""
    from icub_drake.robot.pass_plan import ON_TABLE, PassPlan

    _, station = source
    path = np.c_[np.linspace(-0.26, -0.20, 50), np.full(50, 0.12), np.r_[np.full(40, TABLE_Z), np.linspace(TABLE_Z, TABLE_Z + 0.01, 10)]]
    plant, face, joints = station.plant, sponge_face_frame(station), station.robot.arm_joints
    context = plant.CreateDefaultContext()
    plan = PassPlan(path, lambda p: sponge_ik(plant, context, face, joints, p), station.home_positions, TABLE_Z, 6.0,
                    scenario.contact.sponge_hydroelastic_modulus)
    on, off = plan.at(plan.t_path + 0.3 * plan.path_duration), plan.at(plan.t_lift - 1e-6)
    assert on.press_N == pytest.approx(6.0) and on.p_W[2] < TABLE_Z
    # Lifted 1 cm by the model: up off the table (the first ON_TABLE of height counts as the table).
    assert off.press_N < 0.1 and off.p_W[2] == pytest.approx(TABLE_Z + 0.01 - ON_TABLE, abs=1e-4)


def test_nothing_to_clean_rests_at_home_for_the_whole_pass(source):
    system, station = source
    context = at(system, FRAMES, 0.0, task="none")
    plan = system.plan(context)
    assert not plan.clipped and not plan.in_contact(5.0)
    for t in (0.1, 3.0, 6.0, system.period - 0.1):
        context.SetTime(t)
        assert system.GetOutputPort("cartesian").Eval(context)[0] == 0.0
        assert system.GetOutputPort("press_force").Eval(context)[0] == 0.0
        np.testing.assert_allclose(system.GetOutputPort("q_desired").Eval(context), station.home_positions)
    assert np.isnan(system.GetOutputPort("planned_path").Eval(context)).all()  # no path


def test_on_a_lower_table_the_path_lies_on_that_table_not_above_it(source, scenario):
    """The TP-GMM's root frame knows the demonstrations' table height; the path follows the table."""
    system, station = source
    lower = TABLE_Z - 0.03
    moved = TpGmrTrajectorySource(system._models, system._ik, station.home_positions, lower, {"wipe": 6.0, "sweep": 3.0},
                                  scenario.contact.sponge_hydroelastic_modulus, demo_table_z=TABLE_Z)
    here, there = system.path_for("wipe", FRAMES), moved.path_for("wipe", FRAMES)
    np.testing.assert_allclose(there[:, :2], here[:, :2], atol=1e-12)
    np.testing.assert_allclose(there[:, 2] - lower, here[:, 2] - TABLE_Z, atol=1e-12)
    # Without the demonstrations' height the GMR pulls the path towards the old table top.
    naive = TpGmrTrajectorySource(system._models, system._ik, station.home_positions, lower, {"wipe": 6.0, "sweep": 3.0},
                                  scenario.contact.sponge_hydroelastic_modulus, demo_table_z=lower)
    assert np.median(naive.path_for("wipe", FRAMES)[:, 2] - lower) > 0.004

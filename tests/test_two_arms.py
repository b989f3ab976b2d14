"""The station with both arms working (models/scenarios/both_arms.yaml): ports, mirror symmetry, the hold,
the eye's view of the whole table, wiping under the left sponge and the arms' collision filter."""

import numpy as np
import pytest
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from icub_drake.config import ScenarioError, load_scenario, scenario_from_dict, scenario_to_dict
from icub_drake.dirt.spec import Scribble
from icub_drake.dirt.spec import DirtSpec
from icub_drake.learning.mirror import mirror_rotations
from icub_drake.robot.eye_camera import project
from icub_drake.robot.icub import arm_bodies
from icub_drake.robot.ik import sponge_ik
from icub_drake.station import bin_inside, build_station, set_dirt, sponge_face_frame

SIDES = ("right", "left")


@pytest.fixture(scope="module")
def both():
    return build_station(load_scenario("both_arms"))


def _home_context(station):
    context = station.diagram.CreateDefaultContext()
    for side in SIDES:
        station.diagram.GetInputPort(f"{side}_arm.position_commanded").FixValue(context, station.arm_home(side))
        station.diagram.GetInputPort(f"{side}_arm.torque_feedforward").FixValue(context, np.zeros(7))
    return context


def test_each_arm_has_its_own_ports_and_actuators(both):
    d = both.diagram
    inputs = {d.get_input_port(i).get_name() for i in range(d.num_input_ports())}
    outputs = {d.get_output_port(i).get_name() for i in range(d.num_output_ports())}
    assert inputs == {f"{side}_arm.{port}" for side in SIDES for port in ("position_commanded", "torque_feedforward")}
    assert {f"{side}_arm.{port}" for side in SIDES for port in ("position_measured", "velocity_estimated")} <= outputs
    assert both.plant.num_actuators() == 14
    assert [j.name() for j in both.robot.arms["left"].joints][0] == "l_shoulder_pitch"


def test_the_right_arm_station_has_no_left_arm_ports(station):
    names = {station.diagram.get_input_port(i).get_name() for i in range(station.diagram.num_input_ports())}
    assert not any(name.startswith("left_arm.") for name in names)
    assert list(station.robot.arms) == ["right"] and station.plant.num_actuators() == 7
    with pytest.raises(ValueError, match=r"arm 'left' does not work in scenario 'default'; its arms: \['right'\]"):
        sponge_face_frame(station, "left")


@pytest.mark.parametrize("q_deg", [None, [-45.0, 30.0, 30.0, 70.0, 0.0, -20.0, 0.0], [-20.0, 55.0, 50.0, 90.0, 30.0, -10.0, 5.0]])
def test_left_sponge_mirrors_the_right_one_at_equal_angles(both, q_deg):
    """The model's arms, and the sponges welded to them, are mirror images through y = 0 (to 1 µm)."""
    plant = both.plant
    context = plant.CreateDefaultContext()
    if q_deg is not None:
        for side in SIDES:
            for joint, q in zip(both.robot.arms[side].joints, np.deg2rad(q_deg)):
                joint.set_angle(context, q)
    X_r = sponge_face_frame(both, "right").CalcPoseInWorld(context)
    X_l = sponge_face_frame(both, "left").CalcPoseInWorld(context)
    np.testing.assert_allclose(X_l.translation(), X_r.translation() * [1, -1, 1], atol=1e-5)
    np.testing.assert_allclose(X_l.rotation().matrix(), mirror_rotations(X_r.rotation().matrix()), atol=1e-4)
    assert abs(X_r.translation()[1]) > 0.03  # off the middle: the check means something


def test_both_arms_hold_their_home_under_gravity_compensation(both):
    context = _home_context(both)
    Simulator(both.diagram, context).AdvanceTo(0.5)
    for side in SIDES:
        q = both.diagram.GetOutputPort(f"{side}_arm.position_measured").Eval(context)
        np.testing.assert_allclose(q, both.arm_home(side), atol=1e-3)


def test_the_eye_sees_the_whole_table_and_no_robot(both):
    context = _home_context(both)
    labels = both.diagram.GetOutputPort("camera.label_image").Eval(context).data[:, :, 0]
    plant, cam, X_CW = both.plant, both.scenario.camera, both.X_WC.inverse()
    seen = {plant.get_body(BodyIndex(int(v))).name() for v in np.unique(labels) if 0 <= v < plant.num_bodies()}
    robot = {plant.get_body(i).name() for i in plant.GetBodyIndices(both.robot.instance)} | {"tool_base", "sponge"}
    assert not seen & robot, f"robot visible: {seen & robot}"
    table = int(plant.GetBodyByName("table_top").index())
    z = both.scenario.table.xyz[2]
    for x in (-0.29, -0.15):
        for y in (-0.27, 0.0, 0.27):
            (u, v), = project(X_CW.multiply(np.array([x, y, z]))[None], cam.fx, cam.fy, cam.cx, cam.cy, cam.k1, cam.k2)
            assert 8 <= u <= cam.width - 8 and 8 <= v <= cam.height - 8, (x, y, u, v)
            assert labels[int(round(v)), int(round(u))] == table, (x, y)


def test_the_wide_bin_lies_under_the_whole_front_edge(both):
    (x0, x1), (y0, y1) = bin_inside(both.scenario)
    assert (y0, y1) == pytest.approx((-0.41, 0.41))
    assert x1 > x0 >= both.scenario.table.xyz[0] - 1e-9  # in the gap between the table's edge and the robot


def test_the_left_sponge_wipes_ink_on_the_left():
    """The left arm presses its sponge and slides 8 cm: the ink under it goes, the right's stays."""
    both = build_station(load_scenario("both_arms"), camera=False)  # its own: it goes into a bigger diagram
    plant = both.plant
    z = both.scenario.table.xyz[2]
    face, joints = sponge_face_frame(both, "left"), both.robot.arms["left"].joints
    plant_context = plant.CreateDefaultContext()
    start, end = np.array([-0.23, -0.08, z - 0.002]), np.array([-0.23, -0.16, z - 0.002])
    q0 = sponge_ik(plant, plant_context, face, joints, start + [0, 0, 0.03], side="left")
    q1 = sponge_ik(plant, plant_context, face, joints, start, q_seed=q0, side="left")
    q2 = sponge_ik(plant, plant_context, face, joints, end, q_seed=q1, side="left")
    trajectory = PiecewisePolynomial.FirstOrderHold([0.0, 0.4, 0.8, 2.0], np.column_stack([q0, q1, q1, q2]))
    builder = DiagramBuilder()
    builder.AddSystem(both.diagram)
    source = builder.AddSystem(TrajectorySource(trajectory))
    builder.Connect(source.get_output_port(), both.diagram.GetInputPort("left_arm.position_commanded"))
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    station_context = both.diagram.GetMyMutableContextFromRoot(context)
    both.diagram.GetInputPort("right_arm.position_commanded").FixValue(station_context, both.arm_home("right"))
    for side in SIDES:
        both.diagram.GetInputPort(f"{side}_arm.torque_feedforward").FixValue(station_context, np.zeros(7))
    for joint, q in zip(joints, q0):
        joint.set_angle(plant.GetMyMutableContextFromRoot(context), q)
    lines = [np.array([[-0.23, -0.10], [-0.23, -0.14]]), np.array([[-0.23, 0.10], [-0.23, 0.14]])]
    set_dirt(both, context, DirtSpec(task="wipe", scribble=Scribble(strokes=lines, width=0.006)))
    dirt_context = both.table_dirt.GetMyContextFromRoot(context)
    _, ys = both.table_dirt.ink_grid(dirt_context).cell_centers()
    halves = lambda grid: (grid.amount[ys < 0].sum(dtype=float), grid.amount[ys > 0].sum(dtype=float))
    left_before, right_before = halves(both.table_dirt.ink_grid(dirt_context))
    Simulator(diagram, context).AdvanceTo(2.1)
    left, right = halves(both.table_dirt.ink_grid(dirt_context))
    assert left_before == pytest.approx(right_before) and left_before > 50  # both lines lie on the grid
    assert left < 0.4 * left_before, (left, left_before)  # wiped under the left sponge
    assert right == right_before  # the right arm stayed home


def test_the_arms_may_touch_each_other_but_nothing_else_of_the_robot(both):
    """The collision filter keeps one arm's links, hand and sponge collidable with the other's, so that a
    touch between the arms shows in the contact results; the rest of the robot stays filtered."""
    plant, inspector = both.plant, both.scene_graph.model_inspector()
    right, left = ([g for body in arm_bodies(plant, both.robot, side) for g in plant.GetCollisionGeometriesForBody(body)]
                   for side in SIDES)
    assert len(right) == len(left) == 6  # shoulder (2), upper arm, forearm, hand and the sponge
    assert not any(inspector.CollisionFiltered(a, b) for a in right for b in left)
    chest = plant.GetCollisionGeometriesForBody(plant.GetBodyByName("chest"))
    assert all(inspector.CollisionFiltered(c, g) for c in chest for g in right + left)
    assert all(inspector.CollisionFiltered(a, b) for a in right for b in right if a != b)


@pytest.mark.parametrize("arms, match", [
    (["right", "middle"], r"arms: \['right', 'middle'\]; expected one of \[\['right'\], \['right', 'left'\]\]"),
    (["left", "left"], r"arms: \['left', 'left'\]; expected one of"),
    (["left", "right"], r"arms: \['left', 'right'\]; expected one of"),
    (["left"], r"arms: \['left'\]; expected one of"),
    ([], r"arms: \[\]; expected one of"),
])
def test_bad_arms_are_named(arms, match):
    data = scenario_to_dict(load_scenario("default"))
    data["arms"] = arms
    with pytest.raises(ScenarioError, match=match):
        scenario_from_dict(data)


def test_a_working_left_arm_cannot_be_fixed_and_its_config_is_checked():
    data = scenario_to_dict(load_scenario("both_arms"))
    data["fixed_joints_deg"]["l_elbow"] = 10.0
    with pytest.raises(ScenarioError, match=r"fixed_joints_deg\.l_elbow: a left-arm joint cannot be fixed while the left arm works"):
        scenario_from_dict(data)
    data = scenario_to_dict(load_scenario("both_arms"))
    data["left_arm"]["kd"] = [1.0]
    with pytest.raises(ScenarioError, match=r"left_arm\.kd: expected 7 values"):
        scenario_from_dict(data)
    data = scenario_to_dict(load_scenario("both_arms"))
    data["left_arm"]["home_deg"][3] = 150.0
    with pytest.raises(ScenarioError, match=r"left_arm\.home_deg\[3\] \(l_elbow\): 150\.00° is outside the joint's limits"):
        build_station(scenario_from_dict(data), camera=False)


def test_sponges_that_overlap_are_seen_by_the_collision_query(both):
    """Both sponges flat over the middle of the table, 4 cm apart across 13 cm faces: Drake's query
    reports the pair, which is how an episode counts arm-to-arm contacts."""
    plant, z = both.plant, both.scenario.table.xyz[2]
    context = _home_context(both)
    plant_context = plant.GetMyMutableContextFromRoot(context)
    for side, y in (("right", 0.02), ("left", -0.02)):
        arm = both.robot.arms[side]
        q = sponge_ik(plant, plant_context, sponge_face_frame(both, side), arm.joints, np.array([-0.24, y, z + 0.05]), side=side)
        for joint, qi in zip(arm.joints, q):
            joint.set_angle(plant_context, qi)
    query = both.diagram.GetOutputPort("scene_graph.query_object").Eval(context)
    inspector = query.inspector()
    sponges = {plant.GetCollisionGeometriesForBody(plant.GetBodyByName("sponge", both.robot.arms[s].tool_instance))[0] for s in SIDES}
    pairs = [{p.id_A, p.id_B} for p in query.ComputePointPairPenetration()]
    assert sponges in pairs, [(inspector.GetName(a), inspector.GetName(b)) for a, b in map(tuple, pairs)]


def test_the_ink_grid_spans_the_tables_that_the_working_arms_clean():
    from icub_drake.dirt.ink import GRID_Y, InkGrid, grid_y

    assert grid_y() == GRID_Y and grid_y(["left"]) == (-GRID_Y[1], -GRID_Y[0])
    assert grid_y(["right", "left"]) == (-0.30, 0.30)
    both_grid, right_grid = InkGrid.empty(["right", "left"]), InkGrid.empty()
    assert both_grid.shape == (300, 100) and right_grid.shape == (180, 100)
    assert right_grid.y0 == GRID_Y[0]
    with pytest.raises(ValueError, match=r"arms \['middle'\]; expected one or both of \['right', 'left'\]"):
        grid_y(["middle"])

"""TableDirt alone: fixed contact results (from a real press) and fixed sponge poses."""

import numpy as np
import pytest
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.solvers import Solve
from pydrake.systems.analysis import Simulator

from icub_drake.dirt.ink import InkGrid
from icub_drake.robot.ik import sponge_ik
from icub_drake.robot.press_motion import motion_diagram, press_and_slide, start_context
from icub_drake.station import build_station, sponge_face_frame
from icub_drake.systems.table_dirt import PASSAGE_LENGTH, TableDirt


@pytest.fixture(scope="module")
def pressed(scenario):
    """Contact results and body poses of the sponge pressed with 5 N at (−0.22, 0.12)."""
    station = build_station(scenario, camera=False)
    point = [-0.22, 0.12, scenario.table.xyz[2]]
    motion = press_and_slide(station, station.plant.CreateDefaultContext(), point, point, 5.0)
    diagram, sub = motion_diagram(station, motion)
    context = start_context(diagram, station, motion)
    Simulator(diagram, context).AdvanceTo(motion.q.end_time())
    sub_context = sub.GetMyContextFromRoot(context)
    results = sub.GetOutputPort("plant.contact_results").Eval(sub_context)
    poses = list(sub.GetOutputPort("plant.body_poses").Eval(sub_context))
    return station, results, poses


def make(station, **kwargs):
    plant = station.plant
    system = TableDirt(plant, plant.GetBodyByName("sponge"), plant.GetBodyByName("table_top"), **kwargs)
    context = system.CreateDefaultContext()
    full = InkGrid.empty()
    full.amount[:] = 1.0
    system.set_ink(context, full)
    return system, context


def step(system, context, results, poses_first, poses_then):
    """Two updates: the first records the sponge pose, the second wipes by the motion in between."""
    system.GetInputPort("contact_results").FixValue(context, results)
    system.GetInputPort("body_poses").FixValue(context, poses_first)
    simulator = Simulator(system, context)
    simulator.AdvanceTo(0.005)
    system.GetInputPort("body_poses").FixValue(context, poses_then)
    simulator.AdvanceTo(0.015)
    return system.ink_grid(context).amount


def shifted(poses, body_index, dy):
    out = list(poses)
    X = out[body_index]
    out[body_index] = RigidTransform(X.rotation(), X.translation() + [0.0, dy, 0.0])
    return out


def test_sliding_under_pressure_removes_ink_under_the_patch_only(pressed):
    station, results, poses = pressed
    system, context = make(station)
    sponge = int(station.plant.GetBodyByName("sponge").index())
    ink = step(system, context, results, poses, shifted(poses, sponge, 0.01))
    expected = (1 - 0.6) ** (0.01 / PASSAGE_LENGTH)
    wiped = ink < 1.0
    # The patch is the 13 × 5 cm face: about 1600 cells of 2 mm.
    assert 1300 < wiped.sum() < 1800
    assert np.allclose(ink[wiped], expected, atol=1e-6)
    xs, ys = InkGrid.empty().cell_centers()
    yy, xx = np.meshgrid(ys, xs, indexing="ij")
    assert abs(xx[wiped].mean() + 0.22) < 0.005 and abs(yy[wiped].mean() - 0.12) < 0.005
    fraction = system.GetOutputPort("ink_removed_fraction").Eval(context)[0]
    assert fraction == pytest.approx(wiped.sum() * (1 - expected) / ink.size, rel=1e-6)


def test_no_sliding_no_wiping(pressed):
    station, results, poses = pressed
    system, context = make(station)
    assert step(system, context, results, poses, poses).min() == 1.0


def test_pressure_below_threshold_does_not_wipe(pressed):
    station, results, poses = pressed
    system, context = make(station, pressure_threshold=1e5)
    sponge = int(station.plant.GetBodyByName("sponge").index())
    assert step(system, context, results, poses, shifted(poses, sponge, 0.01)).min() == 1.0


@pytest.fixture(scope="module")
def bare_station(scenario):
    return build_station(scenario, camera=False)


def touching(station, depth, tilt=0.0):
    """Contact results and body poses with the sponge face's centre `depth` m into the table at (−0.22, 0.12)
    (negative: above it), the face turned by `tilt` rad about its own x axis (its 5 cm side: the 13 cm
    length tips), after one plant step from rest there (the plant reports the contact of its last step)."""
    plant, face = station.plant, sponge_face_frame(station)
    diagram = station.diagram
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    p = np.array([-0.22, 0.12, station.scenario.table.xyz[2] - depth])
    plant.SetPositions(plant_context, sponge_ik(plant, plant_context, face, station.robot.arm_joints, p))
    # The face exactly flat (sponge_ik's is within 0.2°) at sponge_ik's yaw, then tilted.
    x = face.CalcPoseInWorld(plant_context).rotation().matrix()[:, 0] * [1.0, 1.0, 0.0]
    x /= np.linalg.norm(x)
    R_flat = RotationMatrix(np.column_stack([x, np.cross([0.0, 0.0, -1.0], x), [0.0, 0.0, -1.0]]))
    ik = InverseKinematics(plant, plant_context)
    ik.AddPositionConstraint(face, np.zeros(3), plant.world_frame(), p - 1e-6, p + 1e-6)
    ik.AddOrientationConstraint(plant.world_frame(), R_flat @ RotationMatrix(AngleAxis(tilt, [1.0, 0.0, 0.0])), face,
                                RotationMatrix(), 1e-6)
    result = Solve(ik.prog(), plant.GetPositions(plant_context))
    assert result.is_success()
    q = result.GetSolution(ik.q())
    plant.SetPositions(plant_context, q)
    diagram.GetInputPort("right_arm.position_commanded").FixValue(context, q)
    diagram.GetInputPort("right_arm.torque_feedforward").FixValue(context, np.zeros(7))
    Simulator(diagram, context).AdvanceTo(plant.time_step())
    return diagram.GetOutputPort("plant.contact_results").Eval(context), list(diagram.GetOutputPort("plant.body_poses").Eval(context))


def wiped_cells(station, results, poses, **kwargs):
    """How many cells of a full grid a 1 cm slide along y wipes with these contact results."""
    system, context = make(station, **kwargs)
    sponge = int(station.plant.GetBodyByName("sponge").index())
    return int((step(system, context, results, poses, shifted(poses, sponge, 0.01)) < 1.0).sum())


# The field's pressure is at most about E·depth / 2.5 cm (E = 10 kPa): 0.2 mm deep ≈ 90 Pa, 2 mm ≈ 800 Pa, both
# sides of the 150 Pa threshold. Tilted by 0.01 rad the face's ends are ±0.65 mm from its centre.
@pytest.mark.parametrize("depth, tilt", [(0.0002, 0.0), (-0.00035, 0.01)], ids=["lifted_flat_0.2mm_deep", "tilted_one_edge_0.3mm_deep"])
def test_a_lifted_or_tilted_sponge_under_the_default_threshold_slides_without_wiping(bare_station, depth, tilt):
    results, poses = touching(bare_station, depth, tilt)
    # The sponge touches the table and slides: without the threshold the same slide wipes.
    assert wiped_cells(bare_station, results, poses, pressure_threshold=0.0) > 100
    assert wiped_cells(bare_station, results, poses) == 0


def test_a_pressed_sponge_wipes_and_a_half_pressed_one_only_where_pressed_at_the_default_threshold(bare_station):
    results, poses = touching(bare_station, 0.002)  # flat, 2 mm deep
    pressed = wiped_cells(bare_station, results, poses)
    assert pressed > 1000 and pressed == wiped_cells(bare_station, results, poses, pressure_threshold=0.0)
    # The face's centre on the table, tilted by 0.01 rad: one end 0.65 mm deep (≈ 260 Pa), the other lifted.
    results, poses = touching(bare_station, 0.0, 0.01)
    touched = wiped_cells(bare_station, results, poses, pressure_threshold=0.0)
    half = wiped_cells(bare_station, results, poses)
    assert 0.3 * touched < half < 0.7 * touched


def test_bad_parameters_and_grids_are_named(pressed):
    station = pressed[0]
    plant = station.plant
    with pytest.raises(ValueError, match=r"fraction_per_passage = 1.5; expected a fraction in \(0, 1\)"):
        TableDirt(plant, plant.GetBodyByName("sponge"), plant.GetBodyByName("table_top"), fraction_per_passage=1.5)
    system, context = make(station)
    with pytest.raises(ValueError, match=r"ink grid has shape \(3, 3\); expected \(180, 100\)"):
        system.set_ink(context, InkGrid(np.zeros((3, 3), np.float32)))


def test_a_pressed_slide_over_a_scribble_wipes_it_in_the_station(fresh_scenario):
    """Closed loop in the station: a 5 N slide along y over a stroke across it removes most of its ink."""
    from icub_drake.dirt.spec import DirtSpec, Scribble
    from icub_drake.station import set_dirt

    station = build_station(fresh_scenario, camera=False)
    z = fresh_scenario.table.xyz[2]
    motion = press_and_slide(station, station.plant.CreateDefaultContext(), [-0.22, 0.04, z], [-0.22, 0.20, z], 5.0)
    diagram, sub = motion_diagram(station, motion)
    context = start_context(diagram, station, motion)
    # A 4 cm stroke along x, in the middle of the slide; the sponge (5 cm deep) covers it.
    stroke = np.array([[-0.24, 0.12], [-0.20, 0.12]])
    set_dirt(station, context, DirtSpec("wipe", scribble=Scribble((stroke,), 0.006)))
    sub_context = sub.GetMyContextFromRoot(context)
    assert sub.GetOutputPort("table_dirt.ink_removed_fraction").Eval(sub_context)[0] == 0.0
    Simulator(diagram, context).AdvanceTo(motion.q.end_time())
    removed = sub.GetOutputPort("table_dirt.ink_removed_fraction").Eval(sub_context)[0]
    # A cell under the sponge slides 13 cm (its width along y): 1 − 0.4^(13/5) ≈ 0.91 of its ink goes.
    assert 0.8 < removed < 0.97

"""TableDirt alone: fixed contact results (from a real press) and fixed sponge poses."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.systems.analysis import Simulator

from icub_drake.dirt.ink import InkGrid
from icub_drake.robot.press_motion import motion_diagram, press_and_slide, start_context
from icub_drake.station import build_station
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

"""`LentilRest`: lentils lying still away from the sponge are locked, and woken by the sponge or a moving lentil."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.analysis import Simulator

from icub_drake.lentil_rest import NEIGHBOUR, WAKE_DISTANCE, LentilRest
from icub_drake.station import build_station


@pytest.fixture(scope="module")
def station(scenario):
    return build_station(scenario, camera=False, lentils=3)


def _context(station, positions):
    context = station.diagram.CreateDefaultContext()
    station.diagram.GetInputPort("right_arm.position_commanded").FixValue(context, station.home_positions)
    station.diagram.GetInputPort("right_arm.torque_feedforward").FixValue(context, np.zeros(7))
    plant_context = station.plant.GetMyMutableContextFromRoot(context)
    for body, p in zip(station.lentils, positions):
        station.plant.SetFreeBodyPose(plant_context, body, RigidTransform(p))
    return context, plant_context


def test_lentils_lying_still_far_from_the_sponge_are_locked_and_stay_exactly_where_they_lie(station, scenario):
    z = scenario.table.xyz[2] + 0.001
    context, plant_context = _context(station, [[-0.25, 0.05, z], [-0.22, 0.12, z], [-0.19, 0.2, z]])
    rest = LentilRest(station)
    assert len(rest) == 3 and not rest.locked(plant_context).any()
    rest.update(plant_context)
    assert rest.locked(plant_context).all()
    before = station.plant.GetPositions(plant_context).copy()
    Simulator(station.diagram, context).AdvanceTo(0.2)
    lentils = [station.plant.GetFreeBodyPose(plant_context, b).translation() for b in station.lentils]
    assert np.array_equal(np.array(lentils), np.array([before[b.floating_positions_start() + 4:][:3] for b in station.lentils]))


def test_a_moving_lentil_stays_free_and_wakes_a_locked_neighbour(station, scenario):
    z = scenario.table.xyz[2] + 0.001
    context, plant_context = _context(station, [[-0.25, 0.05, z], [-0.25, 0.05 + 0.6 * NEIGHBOUR, z], [-0.19, 0.2, z]])
    rest = LentilRest(station)
    rest.update(plant_context)
    assert rest.locked(plant_context).all()
    first = station.lentils[0]
    rest._joints[0].Unlock(plant_context)
    station.plant.SetFreeBodySpatialVelocity(plant_context, first, SpatialVelocity(np.zeros(3), [0.05, 0.0, 0.0]))
    rest.update(plant_context)
    assert rest.locked(plant_context).tolist() == [False, False, True]


def test_the_sponge_coming_near_wakes_a_lentil(station, scenario):
    from icub_drake.station import sponge_face_frame

    context, plant_context = _context(station, [[-0.25, 0.05, scenario.table.xyz[2] + 0.001]] * 3)
    face = sponge_face_frame(station).CalcPoseInWorld(plant_context).translation()
    centre = station.plant.EvalBodyPoseInWorld(plant_context, station.plant.GetBodyByName("sponge")).translation()
    normal = (face - centre) / np.linalg.norm(face - centre)  # out of the face, wherever the arm holds it
    below = face + 0.5 * WAKE_DISTANCE * normal  # closer than the wake distance
    far = face + 2.0 * WAKE_DISTANCE * normal
    for body, p in zip(station.lentils, [below, far, [-0.25, 0.05, scenario.table.xyz[2] + 0.001]]):
        station.plant.SetFreeBodyPose(plant_context, body, RigidTransform(p))
    rest = LentilRest(station)
    rest.update(plant_context)
    assert rest.locked(plant_context).tolist() == [False, True, True]
    rest._joints[0].Lock(plant_context)  # locked before the sponge came near: woken
    rest.update(plant_context)
    assert rest.locked(plant_context).tolist() == [False, True, True]

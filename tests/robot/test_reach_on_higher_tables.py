"""On a table up to 3 cm higher the torso leans back and the arm reaches the front edge flat again."""

import copy

import numpy as np
import pytest

from icub_drake import reach
from icub_drake.appearance import moved
from icub_drake.config import load_scenario
from icub_drake.robot.ik import sponge_ik
from icub_drake.station import build_station, sponge_face_frame

EDGE_Y = np.arange(0.0, 0.261, 0.02)


def flat_at_the_front_edge(scenario) -> int:
    """How many of the reach map's front-edge points (where sweeps end) the right arm's sponge lies flat on."""
    station = build_station(scenario, camera=False)
    plant, face, joints = station.plant, sponge_face_frame(station), station.robot.arm_joints
    context = plant.CreateDefaultContext()
    z = scenario.table.xyz[2]
    n = 0
    for y in EDGE_Y:
        try:
            sponge_ik(plant, context, face, joints, np.array([float(reach.edge_reach_x(y)), y, z]))
            n += 1
        except ValueError:
            pass
    return n


@pytest.mark.parametrize("lift", [0.01, 0.03])
def test_the_leaned_torso_gives_the_arm_the_front_edge_of_a_higher_table(lift):
    higher = moved(load_scenario("default"), table_dz_m=lift)
    assert higher.fixed_joints_deg["torso_pitch"] < 0
    assert flat_at_the_front_edge(higher) >= len(EDGE_Y) - 1
    upright = copy.deepcopy(higher)
    upright.fixed_joints_deg["torso_pitch"] = 0.0  # built directly: the scenario check would refuse it
    assert flat_at_the_front_edge(upright) <= len(EDGE_Y) // 2

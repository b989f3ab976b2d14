"""The project-authored models in models/urdf: geometry, mass and contact roles as documented."""

import numpy as np
import pytest
from pydrake.geometry import Box, Sphere
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

from icub_drake.config import REPO_ROOT
from icub_drake.station import sponge_face_frame


def test_sponge_is_a_compliant_13_by_5_by_6_cm_box_with_the_scenario_modulus(station, scenario):
    plant, inspector = station.plant, station.scene_graph.model_inspector()
    (gid,) = plant.GetCollisionGeometriesForBody(plant.GetBodyByName("sponge"))
    shape = inspector.GetShape(gid)
    assert isinstance(shape, Box)
    assert sorted(np.round([shape.width(), shape.depth(), shape.height()], 4)) == [0.05, 0.06, 0.13]
    props = inspector.GetProximityProperties(gid)
    assert props.HasProperty("hydroelastic", "compliance_type")
    assert props.GetProperty("hydroelastic", "hydroelastic_modulus") == scenario.contact.sponge_hydroelastic_modulus
    assert props.GetProperty("material", "hunt_crossley_dissipation") == scenario.contact.sponge_hunt_crossley_dissipation


def test_sponge_face_is_flat_down_when_the_palm_is_down(station):
    plant = station.plant
    context = plant.CreateDefaultContext()
    X_EF = sponge_face_frame(station).CalcPose(context, plant.GetFrameByName("r_hand_dh_frame"))
    # Same orientation as the hand frame: the face normal is the palm normal (+z), 7.2 cm out.
    np.testing.assert_allclose(X_EF.rotation().matrix(), np.eye(3), atol=1e-12)
    np.testing.assert_allclose(X_EF.translation(), [-0.03, 0.0, 0.072], atol=1e-9)


def test_table_top_is_15_cm_in_front_and_3_cm_below_the_root(station):
    plant = station.plant
    context = plant.CreateDefaultContext()
    inspector = station.scene_graph.model_inspector()
    body = plant.GetBodyByName("table_top")
    (gid,) = plant.GetCollisionGeometriesForBody(body)
    X_WG = body.EvalPoseInWorld(context).multiply(inspector.GetPoseInFrame(gid))
    box = inspector.GetShape(gid)
    top = X_WG.translation()[2] + box.height() / 2
    front = X_WG.translation()[0] + box.width() / 2
    assert top == pytest.approx(-0.03) and front == pytest.approx(-0.15)


def test_bin_stands_in_the_gap_below_the_table_top(station):
    plant = station.plant
    X_WB = plant.GetBodyByName("bin").EvalPoseInWorld(plant.CreateDefaultContext())
    x, y, z = X_WB.translation()
    # Its table-side wall stands just under the table's front edge (no gap a lentil could fall through),
    # its robot-side wall before the robot's chest.
    assert x - 0.035 < -0.15 < x - 0.025 and x + 0.035 < -0.07
    assert z < -0.03  # the rim is below the table top, so swept lentils fall in


def test_lentil_is_a_5_mm_disc_of_about_60_mg():
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.001)
    Parser(plant).AddModels(str(REPO_ROOT / "models" / "urdf" / "lentil.urdf"))
    plant.Finalize()
    body = plant.GetBodyByName("lentil")
    assert 5e-5 <= body.default_mass() <= 7e-5
    inspector = scene_graph.model_inspector()
    spheres = plant.GetCollisionGeometriesForBody(body)
    assert len(spheres) == 3
    extent = []
    for gid in spheres:
        shape, p = inspector.GetShape(gid), inspector.GetPoseInFrame(gid).translation()
        assert isinstance(shape, Sphere) and p[2] == 0.0
        extent.append(np.hypot(p[0], p[1]) + shape.radius())
        assert shape.radius() == pytest.approx(0.001)  # 2 mm thick
    assert np.allclose(extent, 0.0025, atol=1e-5)  # 5 mm across


def test_a_lentil_rests_still_on_the_table(fresh_scenario):
    from pydrake.systems.analysis import Simulator

    from icub_drake.dirt.spec import DirtSpec
    from icub_drake.station import build_station, set_dirt

    station = build_station(fresh_scenario, camera=False, lentils=2)
    diagram = station.diagram
    context = diagram.CreateDefaultContext()
    diagram.GetInputPort("right_arm.position_commanded").FixValue(context, station.home_positions)
    diagram.GetInputPort("right_arm.torque_feedforward").FixValue(context, np.zeros(7))
    set_dirt(station, context, DirtSpec("sweep", lentils=np.array([[-0.22, 0.10], [-0.22, 0.106]])))
    Simulator(diagram, context).AdvanceTo(0.5)
    plant_context = station.plant.GetMyContextFromRoot(context)
    for body, xy in zip(station.lentils, [[-0.22, 0.10], [-0.22, 0.106]]):
        X = station.plant.EvalBodyPoseInWorld(plant_context, body)
        assert np.linalg.norm(X.translation()[:2] - xy) < 1e-4
        assert X.translation()[2] == pytest.approx(fresh_scenario.table.xyz[2] + 0.001, abs=1e-4)
        assert np.abs(station.plant.EvalBodySpatialVelocityInWorld(plant_context, body).rotational()).max() < 1e-3


def test_a_spinning_lentil_in_flight_keeps_its_spin(fresh_scenario):
    """Torque-free, a lentil's spin is constant. The discrete plant integrates the gyroscopic term
    ω × (I ω) explicitly, which pumps energy into a body spinning about a non-principal axis at a 2 ms
    step (a disc's inertia, 100x enlarged, went from 340 to 2300 rad/s in a campaign episode and its
    quaternion overflowed: "the plant state is not finite"); the lentil's isotropic inertia has no
    gyroscopic term at all."""
    from pydrake.multibody.math import SpatialVelocity
    from pydrake.systems.analysis import Simulator

    from icub_drake.station import build_station

    station = build_station(fresh_scenario, camera=False, lentils=1)
    diagram, plant, (lentil,) = station.diagram, station.plant, station.lentils
    context = diagram.CreateDefaultContext()
    diagram.GetInputPort("right_arm.position_commanded").FixValue(context, station.home_positions)
    diagram.GetInputPort("right_arm.torque_feedforward").FixValue(context, np.zeros(7))
    plant_context = plant.GetMyMutableContextFromRoot(context)
    # High above the floor, far from the robot: 1 s of free fall touches nothing.
    plant.SetFreeBodyPose(plant_context, lentil, RigidTransform([-1.0, 1.5, 10.0]))
    w0 = 400.0 * np.array([1.0, 0.3, 1.0]) / np.linalg.norm([1.0, 0.3, 1.0])
    plant.SetFreeBodySpatialVelocity(plant_context, lentil, SpatialVelocity(w0, np.zeros(3)))
    Simulator(diagram, context).AdvanceTo(1.0)
    w = plant.EvalBodySpatialVelocityInWorld(plant_context, lentil).rotational()
    assert np.linalg.norm(w) == pytest.approx(400.0, rel=1e-3)
    assert np.isfinite(plant.GetPositions(plant_context)).all()

"""The project-authored models in models/urdf: geometry, mass and contact roles as documented."""

import numpy as np
import pytest
from pydrake.geometry import Box, Cylinder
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
    assert -0.15 < x - 0.035 and x + 0.035 < -0.07  # between the table edge and the robot's chest
    assert z < -0.03  # the rim is below the table top, so swept lentils fall in


def test_lentil_is_a_5_mm_disc_of_about_60_mg():
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.001)
    Parser(plant).AddModels(str(REPO_ROOT / "models" / "urdf" / "lentil.urdf"))
    plant.Finalize()
    body = plant.GetBodyByName("lentil")
    assert 5e-5 <= body.default_mass() <= 7e-5
    (gid,) = plant.GetCollisionGeometriesForBody(body)
    shape = scene_graph.model_inspector().GetShape(gid)
    assert isinstance(shape, Cylinder)
    assert shape.radius() == pytest.approx(0.0025) and shape.length() == pytest.approx(0.002)

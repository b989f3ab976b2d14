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
    # Against a lentil the foam is a flat punch 5 mm across, E·d shared by the lentil's three spheres.
    modulus = scenario.contact.sponge_hydroelastic_modulus
    assert props.GetProperty("material", "point_contact_stiffness") == pytest.approx(modulus * 0.005 / 3)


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


def _lentil_under_a_pressed_sponge(scenario, travel_s: float = 0.4, speed: float = 0.1) -> tuple[float, float]:
    """The sponge tool, face down and pressed on the table by 2.5 N (the press of a sweep), slid along +x
    at `speed` over a lentil that lies under its face; returns how far the lentil moved along x (m) and
    the face centre's height above the table top at the end (m, negative: sunk into the foam's press).
    Table, lentil and sponge are the project's models with the scenario's contact settings."""
    from pydrake.math import RollPitchYaw
    from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
    from pydrake.multibody.tree import PrismaticJoint, SpatialInertia, UnitInertia
    from pydrake.systems.analysis import Simulator

    from icub_drake.station import _set_proximity

    c = scenario.contact
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(
        time_step=c.time_step, discrete_contact_approximation=c.discrete_contact_approximation,
        contact_model="hydroelastic_with_fallback"), builder)
    urdf = REPO_ROOT / "models" / "urdf"
    (table,) = Parser(plant, "table").AddModels(str(urdf / "table.urdf"))
    table_top = plant.get_body(plant.GetBodyIndices(table)[0])
    plant.WeldFrames(plant.world_frame(), table_top.body_frame())
    Parser(plant, "lentil").AddModels(str(urdf / "lentil.urdf"))
    (tool,) = Parser(plant, "tool").AddModels(str(urdf / "sponge_tool.urdf"))
    # A heavy carriage keeps the speed; a 0.18 kg slider on it presses the tool down by its weight.
    carriage = plant.AddRigidBody("carriage", tool, SpatialInertia(50.0, np.zeros(3), UnitInertia(1, 1, 1)))
    slider = plant.AddRigidBody("slider", tool, SpatialInertia(0.18, np.zeros(3), UnitInertia(1e-3, 1e-3, 1e-3)))
    plant.AddJoint(PrismaticJoint("x", plant.world_frame(), carriage.body_frame(), [1, 0, 0]))
    plant.AddJoint(PrismaticJoint("z", carriage.body_frame(), slider.body_frame(), [0, 0, 1]))
    # Face down: the tool's +z (the palm normal, the face's outward normal) along −z of the world.
    plant.WeldFrames(slider.body_frame(), plant.GetFrameByName("tool_base", tool), RigidTransform(RollPitchYaw(np.pi, 0, 0), np.zeros(3)))
    plant.Finalize()
    _set_proximity(scene_graph, plant, table_top, c.table_friction)
    _set_proximity(scene_graph, plant, plant.GetBodyByName("sponge", tool), c.sponge_friction,
                   c.sponge_hydroelastic_modulus, c.sponge_hunt_crossley_dissipation)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    pc = plant.GetMyMutableContextFromRoot(context)
    x0, face_depth = -0.30, 0.072  # the face lies 7.2 cm out of the palm (sponge_face)
    plant.GetJointByName("x").set_translation(pc, x0 + 0.03)  # the face centre is 3 cm behind the palm origin
    plant.GetJointByName("x").set_translation_rate(pc, speed)
    plant.GetJointByName("z").set_translation(pc, face_depth + 0.0025)  # the face on the 2 mm lentil
    lentil = plant.GetBodyByName("lentil")
    start = np.array([x0 + 0.012, 0.02, 0.001])  # under the face, 1.3 cm behind its leading side
    plant.SetFreeBodyPose(pc, lentil, RigidTransform(start))
    Simulator(diagram, context).AdvanceTo(travel_s)
    face = plant.GetFrameByName("sponge_face", tool).CalcPoseInWorld(pc).translation()[2]
    return float(plant.EvalBodyPoseInWorld(pc, lentil).translation()[0] - start[0]), float(face)


def test_a_lentil_under_the_pressed_sponge_goes_with_it(scenario):
    """A sponge's face grips a lentil (μ = 1) that slides on a laminate top (μ = 0.3), so a lentil the sponge
    lands on is carried (as on a real table), not left behind: a stroke that cannot start behind the
    farthest lentils (the arm's reach ends 1-2 cm past the dirt) still takes them. With one friction for
    both (0.5) the lentil, held by the table with its own weight on top of the press, kept half the speed."""
    travel = 0.1 * 0.4
    moved, _ = _lentil_under_a_pressed_sponge(scenario, 0.4, 0.1)
    assert moved >= 0.75 * travel, f"the lentil moved {moved * 1e3:.1f} mm of the sponge's {travel * 1e3:.0f} mm"


def test_the_pressed_sponge_closes_over_a_lentil_and_stays_on_the_table(scenario):
    """Foam gives under a 2 mm lentil (`station.foam_point_stiffness`): the face stays on the table, pressed
    into it, instead of riding 2 mm up on the lentil as on a pebble (the lentil's own 2000 N/m did that)."""
    _, face_z = _lentil_under_a_pressed_sponge(scenario, 0.4, 0.1)
    assert face_z < 0.0, f"the face is {face_z * 1e3:.2f} mm above the table top with a 2 mm lentil under it"


def test_a_lentil_swept_over_the_edge_falls_into_the_bin_and_rests_on_its_floor(fresh_scenario):
    """Pushed past the table's edge at 0.2 m/s, a lentil falls 15 cm into the bin, comes to rest on its floor
    (no bounce out, no chatter) and stays there; at the bin's far right too."""
    from pydrake.multibody.math import SpatialVelocity
    from pydrake.systems.analysis import Simulator

    from icub_drake.station import BIN_DEPTH, bin_inside, build_station

    station = build_station(fresh_scenario, camera=False, lentils=2)
    diagram, plant = station.diagram, station.plant
    context = diagram.CreateDefaultContext()
    diagram.GetInputPort("right_arm.position_commanded").FixValue(context, station.home_positions)
    diagram.GetInputPort("right_arm.torque_feedforward").FixValue(context, np.zeros(7))
    pc = plant.GetMyMutableContextFromRoot(context)
    table_x, _, table_z = fresh_scenario.table.xyz
    (x0, x1), (y0, y1) = bin_inside(fresh_scenario)
    for body, y in zip(station.lentils, (0.22, y1 - 0.02)):
        plant.SetFreeBodyPose(pc, body, RigidTransform([table_x + 0.0005, y, table_z + 0.001]))  # past the edge
        plant.SetFreeBodySpatialVelocity(pc, body, SpatialVelocity(np.zeros(3), [0.2, 0.0, 0.0]))
    simulator = Simulator(diagram, context)
    floor_z = fresh_scenario.bin.xyz[2] - BIN_DEPTH
    for t in (1.5, 3.0):
        simulator.AdvanceTo(t)
        for body in station.lentils:
            p = plant.EvalBodyPoseInWorld(pc, body).translation()
            v = plant.EvalBodySpatialVelocityInWorld(pc, body)
            assert x0 < p[0] < x1 and y0 < p[1] < y1, p
            assert p[2] == pytest.approx(floor_z + 0.001, abs=5e-4)
            assert np.linalg.norm(v.translational()) < 1e-3 and np.linalg.norm(v.rotational()) < 0.1

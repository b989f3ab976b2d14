"""The station diagram: ports, the right eye's view, the press, and the PD hold."""

import numpy as np
import pytest
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.analysis import Simulator

from icub_drake.robot.eye_camera import project, required_margin
from icub_drake.robot.ik import sponge_ik
from icub_drake.robot.press_motion import (
    SPONGE_FACE_AREA,
    contact_summary,
    motion_diagram,
    press_and_slide,
    start_context,
)
from icub_drake.station import build_station, camera_pose, sponge_face_frame

REACHABLE = [(-0.28, -0.02), (-0.28, 0.28), (-0.16, -0.02), (-0.16, 0.28)]


def test_station_is_named_and_exports_system_dot_port_names(station):
    d = station.diagram
    assert d.get_name() == "station"
    inputs = {d.get_input_port(i).get_name() for i in range(d.num_input_ports())}
    outputs = {d.get_output_port(i).get_name() for i in range(d.num_output_ports())}
    assert inputs == {"right_arm.position_commanded", "right_arm.torque_feedforward"}
    assert {"camera.rgb_image", "camera.depth_image", "plant.contact_results", "plant.state",
            "right_arm.position_measured"} <= outputs
    assert all("." in name for name in inputs | outputs)


def test_camera_sees_a_white_table_at_home(station, home_context):
    rgb = station.diagram.GetOutputPort("camera.rgb_image").Eval(home_context).data[:, :, :3]
    assert rgb.shape == (240, 320, 3)
    labels = station.diagram.GetOutputPort("camera.label_image").Eval(home_context).data[:, :, 0]
    table = station.plant.GetBodyByName("table_top").index()
    on_table = labels == int(table)
    assert on_table.mean() > 0.6  # the table fills most of the view
    table_rgb = rgb[on_table].astype(float)
    assert table_rgb.mean() > 170 and table_rgb.std(axis=0).max() < 25  # bright, near-uniform white
    # The bottom rows see the table's edge and the bin, not sky: real structure, not one colour.
    assert rgb[200:].std() > 20


def _render_intrinsics(station):
    """(colour, depth) CameraInfo of the station's eye: what RgbdSensor renders with."""
    sensor = station.diagram.GetSubsystemByName("camera").GetSubsystemByName("rgbd_sensor")
    return sensor.default_color_render_camera().core().intrinsics(), sensor.default_depth_render_camera().core().intrinsics()


def test_the_eye_renders_with_the_scenarios_intrinsics_and_the_distortion_margin_around_them(station, scenario):
    # The pinhole image is rendered `margin` pixels larger on every side, so that the lens distortion that
    # follows has the pixels it pulls in from outside the 320 × 240 frame: the same focal lengths, the
    # centre shifted by the margin.
    cam = scenario.camera
    assert cam.distortion and cam.fx != cam.fy  # else swapping fx and fy or dropping the margin goes unseen
    margin = required_margin(cam.width, cam.height, cam.fx, cam.fy, cam.cx, cam.cy, cam.k1, cam.k2)
    assert margin > 0
    for info in _render_intrinsics(station):
        assert (info.width(), info.height()) == (cam.width + 2 * margin, cam.height + 2 * margin)
        assert (info.focal_x(), info.focal_y()) == (cam.fx, cam.fy)
        assert (info.center_x(), info.center_y()) == (cam.cx + margin, cam.cy + margin)


def test_without_distortion_the_eye_renders_with_the_scenarios_intrinsics_exactly(fresh_scenario):
    cam = fresh_scenario.camera
    cam.distortion = False
    cam.fx, cam.fy, cam.cx, cam.cy = 300.0, 250.0, 150.0, 130.0  # far apart: a swap or a mix-up shows
    for info in _render_intrinsics(build_station(fresh_scenario)):
        assert (info.width(), info.height(), info.focal_x(), info.focal_y(), info.center_x(), info.center_y()) == \
            (cam.width, cam.height, 300.0, 250.0, 150.0, 130.0)


def test_reachable_rectangle_projects_inside_the_image(scenario):
    cam, X_CW = scenario.camera, camera_pose(scenario).inverse()
    xs, ys = np.meshgrid(np.linspace(-0.28, -0.16, 7), np.linspace(-0.02, 0.28, 7))
    p_W = np.stack([xs.ravel(), ys.ravel(), np.full(xs.size, scenario.table.xyz[2])], axis=1)
    uv = project((X_CW.GetAsMatrix4() @ np.c_[p_W, np.ones(len(p_W))].T).T[:, :3], cam.fx, cam.fy, cam.cx, cam.cy, cam.k1, cam.k2)
    assert np.all(np.isfinite(uv))
    assert uv[:, 0].min() > 5 and uv[:, 0].max() < cam.width - 5
    assert uv[:, 1].min() > 5 and uv[:, 1].max() < cam.height - 5


def test_reachable_rectangle_pixels_show_the_table(station, home_context, scenario):
    """The projected corners land on table pixels in the rendered image (camera pose and render agree)."""
    cam, X_CW = scenario.camera, station.X_WC.inverse()
    labels = station.diagram.GetOutputPort("camera.label_image").Eval(home_context).data[:, :, 0]
    table = int(station.plant.GetBodyByName("table_top").index())
    for x, y in REACHABLE:
        (u, v), = project(X_CW.multiply(np.array([x, y, scenario.table.xyz[2]]))[None], cam.fx, cam.fy, cam.cx, cam.cy, cam.k1, cam.k2)
        assert labels[int(round(v)), int(round(u))] == table


def test_arm_at_home_is_not_in_the_image(station, home_context):
    labels = station.diagram.GetOutputPort("camera.label_image").Eval(home_context).data[:, :, 0]
    plant = station.plant
    seen = {plant.get_body(BodyIndex(int(v))).name() for v in np.unique(labels) if 0 <= v < plant.num_bodies()}
    # None of the robot: its colour (icub.ROBOT_RGBA, for the overview) never reaches the network's input.
    robot_and_tool = {plant.get_body(i).name() for i in plant.GetBodyIndices(station.robot.instance)} | {"tool_base", "sponge"}
    assert "table_top" in seen
    assert not seen & robot_and_tool, f"robot visible: {seen & robot_and_tool}"


def test_arm_over_the_table_is_in_the_image(fresh_scenario):
    """The occlusion test above can fail: with the sponge on the table the arm is seen."""
    station = build_station(fresh_scenario)
    diagram = station.diagram
    context = diagram.CreateDefaultContext()
    plant_context = station.plant.GetMyMutableContextFromRoot(context)
    q = sponge_ik(station.plant, plant_context, sponge_face_frame(station), station.robot.arm_joints, np.array([-0.22, 0.12, -0.02]))
    station.plant.SetPositions(plant_context, q)
    diagram.GetInputPort("right_arm.position_commanded").FixValue(context, q)
    diagram.GetInputPort("right_arm.torque_feedforward").FixValue(context, np.zeros(7))
    labels = diagram.GetOutputPort("camera.label_image").Eval(context).data[:, :, 0]
    assert (labels == int(station.plant.GetBodyByName("sponge").index())).sum() > 200


@pytest.mark.parametrize("press_N", [5.0, 10.0])
def test_pressing_the_sponge_gives_the_commanded_force_over_the_face(fresh_scenario, press_N):
    station = build_station(fresh_scenario, camera=False)
    point = [-0.22, 0.12, fresh_scenario.table.xyz[2]]
    motion = press_and_slide(station, station.plant.CreateDefaultContext(), point, point, press_N)
    diagram, sub = motion_diagram(station, motion)
    context = start_context(diagram, station, motion)
    Simulator(diagram, context).AdvanceTo(motion.q.end_time())
    results = sub.GetOutputPort("plant.contact_results").Eval(sub.GetMyContextFromRoot(context))
    assert results.num_hydroelastic_contacts() == 1
    force, area = contact_summary(results)
    assert abs(force[2]) == pytest.approx(press_N, rel=0.15)
    assert area / SPONGE_FACE_AREA >= 0.6


def test_pd_holds_a_commanded_pose_under_gravity(fresh_scenario):
    station = build_station(fresh_scenario, camera=False)
    diagram = station.diagram
    context = diagram.CreateDefaultContext()
    plant_context = station.plant.GetMyMutableContextFromRoot(context)
    face = sponge_face_frame(station)
    q = sponge_ik(station.plant, plant_context, face, station.robot.arm_joints, np.array([-0.22, 0.12, 0.05]))
    station.plant.SetPositions(plant_context, q)
    p0 = face.CalcPoseInWorld(plant_context).translation()
    diagram.GetInputPort("right_arm.position_commanded").FixValue(context, q)
    diagram.GetInputPort("right_arm.torque_feedforward").FixValue(context, np.zeros(7))
    Simulator(diagram, context).AdvanceTo(2.0)
    drift = np.linalg.norm(face.CalcPoseInWorld(plant_context).translation() - p0)
    assert drift < 1e-3, f"drift {drift * 1e3:.3f} mm"


def test_without_gravity_compensation_the_arm_sags(fresh_scenario):
    """The hold above is owed to gravity compensation, not to a frozen simulation."""

    def sag(compensated: bool) -> float:
        fresh_scenario.arm.gravity_compensation = compensated
        station = build_station(fresh_scenario, camera=False)
        diagram = station.diagram
        context = diagram.CreateDefaultContext()
        diagram.GetInputPort("right_arm.position_commanded").FixValue(context, station.home_positions)
        diagram.GetInputPort("right_arm.torque_feedforward").FixValue(context, np.zeros(7))
        Simulator(diagram, context).AdvanceTo(1.0)
        return np.abs(diagram.GetOutputPort("right_arm.position_measured").Eval(context) - station.home_positions).max()

    # The PD alone holds the raised arm within a fraction of a degree (0.27° with the default gains), so
    # the check is relative: gravity, uncompensated, moves it far more than the compensated hold does.
    with_compensation, without = sag(True), sag(False)
    assert without > np.deg2rad(0.1) and without > 20 * with_compensation, (without, with_compensation)


def test_binned_lentils_lie_on_the_bins_bottom_in_the_eyes_view(scenario):
    from icub_drake.dirt.partial import BIN_INSIDE
    from icub_drake.dirt.spec import DirtSpec
    from icub_drake.eye_view import EyeView
    from icub_drake.station import bin_inside, set_dirt

    # The data set's bin positions lie inside the default bin.
    (x0, x1), (y0, y1) = bin_inside(scenario)
    half = 0.0025  # a lentil's radius
    assert [*BIN_INSIDE.x, *BIN_INSIDE.y] == pytest.approx([x0 + half, x1 - half, y0 + half, y1 - half], abs=1e-9)
    view = EyeView(scenario, lentil_pool=12)
    table = np.array([[-0.22, 0.12]])
    empty = view.render(DirtSpec("sweep", lentils=table)).astype(int)
    binned = np.c_[np.full(10, -0.12), np.linspace(0.10, 0.20, 10)]
    full = view.render(DirtSpec("sweep", lentils=table, binned=binned)).astype(int)
    changed = np.abs(full - empty).sum(axis=2) > 30
    rows = np.flatnonzero(changed.any(axis=1))
    assert changed.sum() >= 10 and rows.min() > 0.7 * changed.shape[0]  # seen, below the table's edge
    plant_context = view.station.plant.GetMyContextFromRoot(view.context)
    z = view.station.plant.EvalBodyPoseInWorld(plant_context, view.station.lentils[1]).translation()[2]
    assert z == pytest.approx(scenario.bin.xyz[2] - 0.15 + 0.001)
    with pytest.raises(ValueError, match=r"binned lentil \(-0.200, 0.100\) m is outside the bin's inside"):
        set_dirt(view.station, view.context, DirtSpec("sweep", lentils=table, binned=np.array([[-0.2, 0.1]])))
    with pytest.raises(ValueError, match=r"the dirt has 1 lentils \(\+ 12 in the bin\)"):
        set_dirt(view.station, view.context, DirtSpec("sweep", lentils=table, binned=np.zeros((12, 2))))

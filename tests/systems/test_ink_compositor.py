"""InkCompositor alone (FixValue) and in the station's camera: ink lands where the camera model says."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.sensors import CameraInfo, ImageDepth32F, ImageRgba8U

from icub_drake.dirt.ink import InkGrid
from icub_drake.dirt.spec import DirtSpec, Scribble
from icub_drake.robot.eye_camera import project
from icub_drake.station import set_dirt
from icub_drake.systems.ink_compositor import InkCompositor, table_lookup_maps

TABLE_Z = -0.03
INFO = CameraInfo(160, 120, 150.0, 150.0, 80.0, 60.0)
# A camera 50 cm above the table looking straight down (optical axis −z of the world).
X_WC = RigidTransform(RollPitchYaw(np.pi, 0, 0), [-0.22, 0.12, TABLE_Z + 0.5])


def ink_dot(x, y):
    grid = InkGrid.empty()
    (col, row), = np.round(grid.to_grid(np.array([[x, y]]))).astype(int)
    grid.amount[row - 1:row + 2, col - 1:col + 2] = 1.0  # a 6 mm dot
    return grid


def composite(grid, depth):
    system = InkCompositor(INFO, X_WC, TABLE_Z)
    context = system.CreateDefaultContext()
    white = ImageRgba8U(INFO.width(), INFO.height())
    white.mutable_data[:] = 255
    depth_image = ImageDepth32F(INFO.width(), INFO.height())
    depth_image.mutable_data[:, :, 0] = depth
    system.GetInputPort("rgb_image_rendered").FixValue(context, white)
    system.GetInputPort("depth_image_rendered").FixValue(context, depth_image)
    system.GetInputPort("ink").FixValue(context, grid.amount.ravel().astype(float))
    return system.GetOutputPort("rgb_image").Eval(context).data[:, :, :3].astype(int)


def redness(rgb):
    return rgb[:, :, 0] - rgb[:, :, 1]


def table_depth():
    return table_lookup_maps(INFO, X_WC, TABLE_Z, InkGrid.empty())[2]


def test_ink_lands_at_the_projected_pixel():
    x, y = -0.20, 0.15
    rgb = composite(ink_dot(x, y), table_depth())
    vs, us = np.nonzero(redness(rgb) > 50)
    (u, v), = project(X_WC.inverse().multiply(np.array([x, y, TABLE_Z]))[None], 150.0, 150.0, 80.0, 60.0)
    assert np.mean(us) == pytest.approx(u, abs=1.0) and np.mean(vs) == pytest.approx(v, abs=1.0)
    # Marker red on white, and only there.
    assert rgb[vs, us, 0].min() > 150 and rgb[vs, us, 1].max() < 120
    assert (redness(rgb) > 50).sum() < 30


def test_ink_disappears_behind_an_occluder():
    x, y = -0.20, 0.15
    depth = table_depth()
    depth[:, :] = np.minimum(depth, 0.3)  # something 30 cm from the camera, 20 cm above the table
    rgb = composite(ink_dot(x, y), depth)
    assert (redness(rgb) > 20).sum() == 0


def test_station_camera_draws_ink_at_the_distorted_projection(station, home_context, scenario):
    """Through RgbdSensor, InkCompositor and LensDistortion: the model's prediction within 1 px."""
    context = home_context.Clone()
    cam = scenario.camera
    set_dirt(station, context, None)
    clean = station.diagram.GetOutputPort("camera.rgb_image").Eval(context).data[:, :, :3].astype(int)
    for x, y in [(-0.22, 0.12), (-0.26, 0.02), (-0.19, 0.22)]:
        spec = DirtSpec("wipe", scribble=Scribble((np.array([[x, y - 0.001], [x, y + 0.001]]),), 0.008))
        set_dirt(station, context, spec)
        rgb = station.diagram.GetOutputPort("camera.rgb_image").Eval(context).data[:, :, :3].astype(int)
        weight = np.clip(redness(rgb) - redness(clean), 0, None).astype(float)
        assert weight.sum() > 0
        vv, uu = np.mgrid[: rgb.shape[0], : rgb.shape[1]]
        u_seen, v_seen = (weight * uu).sum() / weight.sum(), (weight * vv).sum() / weight.sum()
        (u, v), = project(station.X_WC.inverse().multiply(np.array([x, y, scenario.table.xyz[2]]))[None],
                          cam.fx, cam.fy, cam.cx, cam.cy, cam.k1, cam.k2)
        assert u_seen == pytest.approx(u, abs=1.0) and v_seen == pytest.approx(v, abs=1.0)
    set_dirt(station, context, None)
    again = station.diagram.GetOutputPort("camera.rgb_image").Eval(context).data[:, :, :3]
    assert np.array_equal(again, clean)


def test_station_camera_hides_ink_under_the_sponge(fresh_scenario):
    from icub_drake.robot.ik import sponge_ik
    from icub_drake.station import build_station, sponge_face_frame

    station = build_station(fresh_scenario)
    diagram = station.diagram
    context = diagram.CreateDefaultContext()
    diagram.GetInputPort("right_arm.torque_feedforward").FixValue(context, np.zeros(7))
    diagram.GetInputPort("right_arm.position_commanded").FixValue(context, station.home_positions)
    x, y = -0.22, 0.12
    set_dirt(station, context, DirtSpec("wipe", scribble=Scribble((np.array([[x, y - 0.01], [x, y + 0.01]]),), 0.008)))
    clean_context = context.Clone()
    set_dirt(station, clean_context, None)
    port = diagram.GetOutputPort("camera.rgb_image")

    def red_pixels(ctx):
        dirty = port.Eval(ctx).data[:, :, :3].astype(int)
        return ((redness(dirty) - redness(port.Eval(clean_context).data[:, :, :3].astype(int))) > 30).sum()

    assert red_pixels(context) > 20  # visible with the arm at home
    plant_context = station.plant.GetMyMutableContextFromRoot(context)
    q = sponge_ik(station.plant, plant_context, sponge_face_frame(station), station.robot.arm_joints,
                  np.array([x, y, fresh_scenario.table.xyz[2] + 0.01]))
    station.plant.SetPositions(plant_context, q)
    station.plant.SetPositions(station.plant.GetMyMutableContextFromRoot(clean_context), q)
    assert red_pixels(context) == 0  # the sponge hovers 1 cm above it: hidden

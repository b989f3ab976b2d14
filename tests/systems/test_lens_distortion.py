"""LensDistortion alone, with FixValue/Eval: a pixel lands where the camera model says."""

import numpy as np
import pytest
from pydrake.systems.sensors import ImageDepth32F, ImageLabel16I, ImageRgba8U

from icub_drake.robot.eye_camera import project, required_margin
from icub_drake.systems.lens_distortion import LensDistortion

W, H, FX, FY, CX, CY, K1, K2 = 320, 240, 219.88, 220.363, 167.297, 125.909, -0.387, 0.116


@pytest.fixture(scope="module")
def lens():
    margin = required_margin(W, H, FX, FY, CX, CY, K1, K2)
    system = LensDistortion(W, H, FX, FY, CX, CY, K1, K2, margin)
    return system, margin


def fixed_context(system, margin, rgb, depth):
    context = system.CreateDefaultContext()
    big_w, big_h = W + 2 * margin, H + 2 * margin
    image = ImageRgba8U(big_w, big_h)
    image.mutable_data[:] = rgb
    depth_image = ImageDepth32F(big_w, big_h)
    depth_image.mutable_data[:, :, 0] = depth
    system.GetInputPort("rgb_image_pinhole").FixValue(context, image)
    system.GetInputPort("depth_image_pinhole").FixValue(context, depth_image)
    system.GetInputPort("label_image_pinhole").FixValue(context, ImageLabel16I(big_w, big_h))
    return context


@pytest.mark.parametrize("point_C", [(0.0, 0.0, 1.0), (-0.4, -0.3, 1.0), (0.5, 0.35, 1.0), (0.9, 0.6, 1.0)])
def test_a_bright_spot_lands_at_the_distorted_projection(lens, point_C):
    system, margin = lens
    x, y = point_C[0] / point_C[2], point_C[1] / point_C[2]
    # The undistorted render holds the spot at the pinhole projection (shifted by the margin).
    u_pin, v_pin = FX * x + CX + margin, FY * y + CY + margin
    rgb = np.zeros((H + 2 * margin, W + 2 * margin, 4), np.uint8)
    uu, vv = np.meshgrid(np.arange(W + 2 * margin), np.arange(H + 2 * margin))
    rgb[(uu - u_pin) ** 2 + (vv - v_pin) ** 2 <= 2.0**2] = 255
    context = fixed_context(system, margin, rgb, np.ones(rgb.shape[:2], np.float32))
    out = system.GetOutputPort("rgb_image").Eval(context).data[:, :, 0].astype(float)
    assert out.shape == (H, W) and out.max() > 100
    vs, us = np.nonzero(out > 100)
    (u_exp, v_exp), = project(np.array([point_C]), FX, FY, CX, CY, K1, K2)
    assert np.mean(us) == pytest.approx(u_exp, abs=1.0)
    assert np.mean(vs) == pytest.approx(v_exp, abs=1.0)


def test_distortion_pulls_the_corners_in(lens):
    """Barrel distortion: the image corners see farther out than a pinhole of the same focal length."""
    system, margin = lens
    assert margin > 40
    big = (H + 2 * margin, W + 2 * margin)
    depth = np.tile(np.arange(big[1], dtype=np.float32), (big[0], 1))  # depth = render column
    context = fixed_context(system, margin, np.zeros((*big, 4), np.uint8), depth)
    out = system.GetOutputPort("depth_image").Eval(context).data[:, :, 0]
    assert out[0, 0] < margin - 20  # the top-left pixel samples the render well left of the pinhole image
    assert out[H // 2, W // 2] == pytest.approx(W // 2 + margin, abs=1.0)  # no distortion at the centre
    # Depth is never interpolated: each output value is one of the input values.
    assert np.all(out == np.round(out))

"""`LensDistortion`: the distorted 320×240 images of the right eye, from a wider pinhole render.

Drake's `RgbdSensor` renders an ideal pinhole camera. The Lisbon iCub's lens has strong barrel distortion
(k1 = −0.387), which pulls a wider field of view into the image than the pinhole of the same focal
length sees. So the sensor renders a canvas `margin` pixels larger on every side, and this system
resamples it with OpenCV into the image the real camera would deliver.
"""

from __future__ import annotations

import cv2
import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import LeafSystem
from pydrake.systems.sensors import ImageDepth32F, ImageLabel16I, ImageRgba8U

from icub_drake.robot.eye_camera import distortion_maps


class LensDistortion(LeafSystem):
    """Applies the radial distortion (k1, k2) of a calibrated camera to a colour and a depth image.

    .. pydrake_system::

        name: LensDistortion
        input_ports:
        - rgb_image_pinhole
        - depth_image_pinhole
        - label_image_pinhole
        output_ports:
        - rgb_image
        - depth_image
        - label_image

    Inputs are (height + 2·margin, width + 2·margin) renders with the principal point shifted by
    `margin`; outputs are (height, width). Colour is interpolated bilinearly; depth takes the nearest
    sample, and so do labels (the render label of each pixel's geometry), so that no depth or label is
    ever invented across an occlusion edge.
    """

    def __init__(self, width: int, height: int, fx: float, fy: float, cx: float, cy: float,
                 k1: float, k2: float, margin: int):
        super().__init__()
        self._map_x, self._map_y = distortion_maps(width, height, fx, fy, cx, cy, k1, k2, margin)
        big_w, big_h = width + 2 * margin, height + 2 * margin
        self._rgb_in = self.DeclareAbstractInputPort("rgb_image_pinhole", Value(ImageRgba8U(big_w, big_h)))
        self._depth_in = self.DeclareAbstractInputPort("depth_image_pinhole", Value(ImageDepth32F(big_w, big_h)))
        self._label_in = self.DeclareAbstractInputPort("label_image_pinhole", Value(ImageLabel16I(big_w, big_h)))
        self.DeclareAbstractOutputPort("rgb_image", lambda: Value(ImageRgba8U(width, height)), self._calc_rgb)
        self.DeclareAbstractOutputPort("depth_image", lambda: Value(ImageDepth32F(width, height)), self._calc_depth)
        self.DeclareAbstractOutputPort("label_image", lambda: Value(ImageLabel16I(width, height)), self._calc_label)

    def _remap(self, array: np.ndarray, interpolation: int) -> np.ndarray:
        return cv2.remap(array, self._map_x, self._map_y, interpolation, borderMode=cv2.BORDER_REPLICATE)

    def _calc_rgb(self, context, output):
        rgba = self._rgb_in.Eval(context).data
        output.get_mutable_value().mutable_data[:] = self._remap(np.ascontiguousarray(rgba), cv2.INTER_LINEAR)

    def _calc_depth(self, context, output):
        depth = self._depth_in.Eval(context).data[:, :, 0]
        output.get_mutable_value().mutable_data[:, :, 0] = self._remap(np.ascontiguousarray(depth), cv2.INTER_NEAREST)

    def _calc_label(self, context, output):
        label = self._label_in.Eval(context).data[:, :, 0]
        output.get_mutable_value().mutable_data[:, :, 0] = self._remap(np.ascontiguousarray(label), cv2.INTER_NEAREST)

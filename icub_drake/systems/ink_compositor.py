"""`InkCompositor`: the pinhole render with the table's ink drawn where the camera sees the table.

Ink is not geometry (a grid of 18 000 cells would be far too many bodies), so it is drawn onto the
rendered image: every pixel's ray is intersected with the table plane once (the camera is fixed), and at
each frame the ink amount at that point is looked up in the grid. A pixel shows ink only where the depth
image says nothing stands in front of the table (the arm, the sponge, a lentil), so the arm occludes the
scribble as it would a real one. Ink filters the light like a marker's dye: the rendered colour is
multiplied by the ink colour, so table shading stays.
"""

from __future__ import annotations

import cv2
import numpy as np
from pydrake.common.value import Value
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.systems.sensors import CameraInfo, ImageDepth32F, ImageRgba8U

from icub_drake.dirt.ink import InkGrid

MARKER_RED = (200, 25, 35)  # sRGB of a red whiteboard marker on white
# Depth within this of the table plane counts as the table itself (VTK depth is exact to < 1 mm here).
DEPTH_TOLERANCE = 0.003


def table_lookup_maps(info: CameraInfo, X_WC: RigidTransform, table_z: float, grid: InkGrid):
    """Per pixel: the grid coordinates (col, row) where its ray meets the table, and that point's depth.

    Returns map_col, map_row, depth (each (height, width) float32); pixels looking above the horizon get
    depth +inf and grid coordinates −1 (no ink).
    """
    u, v = np.meshgrid(np.arange(info.width()), np.arange(info.height()))
    rays_C = np.stack([(u - info.center_x()) / info.focal_x(), (v - info.center_y()) / info.focal_y(), np.ones(u.shape)], -1)
    rays_W = rays_C @ X_WC.rotation().matrix().T
    p_WC = X_WC.translation()
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (table_z - p_WC[2]) / rays_W[..., 2]  # z-depth, since the rays have unit z in the camera frame
    hits = np.isfinite(t) & (t > 0)
    points = p_WC[:2] + t[..., None] * rays_W[..., :2]
    colrow = grid.to_grid(points.reshape(-1, 2)).reshape(*u.shape, 2)
    map_col = np.where(hits, colrow[..., 0], -1.0).astype(np.float32)
    map_row = np.where(hits, colrow[..., 1], -1.0).astype(np.float32)
    depth = np.where(hits, t, np.inf).astype(np.float32)
    return map_col, map_row, depth


class InkCompositor(LeafSystem):
    """Draws the ink grid onto a colour render of the scene, where the table is visible.

    .. pydrake_system::

        name: InkCompositor
        input_ports:
        - rgb_image_rendered
        - depth_image_rendered
        - ink
        output_ports:
        - rgb_image

    ``ink``: (ny · nx,) amounts in [0, 1], row-major over `grid` (TableDirt's ``ink`` output).
    Images: as the camera `info` (the pinhole render, before lens distortion).
    """

    def __init__(self, info: CameraInfo, X_WC: RigidTransform, table_z: float, grid: InkGrid | None = None):
        super().__init__()
        grid = InkGrid.empty() if grid is None else grid
        self._grid_shape = grid.amount.shape
        map_col, map_row, table_depth = table_lookup_maps(info, X_WC, table_z, grid)
        # Only the pixels that look at the grid can show ink: work on their bounding box alone.
        ny, nx = grid.amount.shape
        on_grid = (map_col > -1) & (map_col < nx) & (map_row > -1) & (map_row < ny)
        rows, cols = np.nonzero(on_grid)
        self._roi = (slice(rows.min(), rows.max() + 1), slice(cols.min(), cols.max() + 1)) if len(rows) else (slice(0, 0), slice(0, 0))
        self._map_col, self._map_row = map_col[self._roi], map_row[self._roi]
        self._table_depth = table_depth[self._roi]
        self._ink_filter = np.asarray(MARKER_RED, np.float32) / 255.0
        w, h = info.width(), info.height()
        self._rgb = self.DeclareAbstractInputPort("rgb_image_rendered", Value(ImageRgba8U(w, h)))
        self._depth = self.DeclareAbstractInputPort("depth_image_rendered", Value(ImageDepth32F(w, h)))
        self._ink = self.DeclareVectorInputPort("ink", BasicVector(grid.amount.size))
        self.DeclareAbstractOutputPort("rgb_image", lambda: Value(ImageRgba8U(w, h)), self._calc)

    def ink_per_pixel(self, context) -> np.ndarray | None:
        """Ink amount (float32) seen at each pixel of the grid's bounding box `_roi` (0 where the table is
        hidden), or None when the table holds no ink."""
        ink = self._ink.Eval(context).reshape(self._grid_shape).astype(np.float32)
        if not ink.any():
            return None
        amount = cv2.remap(ink, self._map_col, self._map_row, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
        depth = self._depth.Eval(context).data[:, :, 0][self._roi]
        visible = depth >= self._table_depth - DEPTH_TOLERANCE
        return np.where(visible, amount, 0.0).astype(np.float32)

    def _calc(self, context, output):
        rgba = self._rgb.Eval(context).data
        out = output.get_mutable_value().mutable_data
        out[:] = rgba
        amount = self.ink_per_pixel(context)
        if amount is None or not amount.any():
            return
        # Multiplicative blend: colour × (1 − a + a · ink_filter), per channel.
        blend = 1.0 - amount[..., None] * (1.0 - self._ink_filter)
        roi = out[self._roi]
        roi[:, :, :3] = np.clip(roi[:, :, :3] * blend + 0.5, 0, 255).astype(np.uint8)

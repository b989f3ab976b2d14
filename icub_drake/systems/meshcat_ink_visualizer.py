"""`MeshcatInkVisualizer`: the table's ink in Meshcat, as patches that fade where the sponge wipes.

Meshcat draws geometry, and the ink is a grid of 18 000 cells, not geometry. So the grid is shown coarser:
square tiles of `tile_cells` × `tile_cells` cells (1 cm by default), each drawn as `levels` stacked-in-place
thin boxes of the marker's colour with opacities 1/levels … 1, of which at most one is visible: the one of
the tile's ink amount, rounded up. A wipe switches tiles to a fainter box, then to none. Meshcat animations
cannot create objects, only change their properties, so every box is created once, at initialisation, for
the tiles that hold ink then; what changes later is their ``visible`` property, which a recording started
on the same Meshcat (`MeshcatVisualizer.StartRecording`) keeps with its time, so a saved replay shows the
ink going as the video does.
"""

from __future__ import annotations

import numpy as np
from pydrake.geometry import Box, Meshcat, Rgba
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, LeafSystem

from icub_drake.dirt.ink import InkGrid
from icub_drake.systems.ink_compositor import MARKER_RED

PATCH_THICKNESS = 0.0004  # m: thin enough to read as ink, thick enough not to flicker against the table top
# A tile whose mean ink is below this shows none: a wipe leaves specks that the eye's image does not show.
MIN_INK = 0.02


class MeshcatInkVisualizer(LeafSystem):
    """Publishes the ink grid to `meshcat` under `prefix` at initialisation and every `publish_period` s.

    .. pydrake_system::

        name: MeshcatInkVisualizer
        input_ports:
        - ink

    ``ink``: (ny · nx,) amounts in [0, 1], row-major over `grid` (TableDirt's ``ink`` output). The patches
    lie on the table plane z = `table_z`. A tile's level is ⌈levels · mean amount of its cells⌉, 0 below
    `MIN_INK` (a pen stroke fills a fraction of a tile, and rounding would drop thin strokes); tiles
    without ink at initialisation get no boxes (ink never appears later: a sponge only removes it).
    """

    def __init__(self, meshcat: Meshcat, table_z: float, grid: InkGrid | None = None, *, tile_cells: int = 5,
                 levels: int = 4, publish_period: float = 0.2, prefix: str = "/dirt/ink"):
        super().__init__()
        if tile_cells < 1 or levels < 1 or not publish_period > 0:
            raise ValueError(f"tile_cells = {tile_cells}, levels = {levels}, publish_period = {publish_period}; "
                             "expected whole numbers ≥ 1 and a period > 0")
        self._meshcat, self._table_z, self._prefix = meshcat, float(table_z), prefix.rstrip("/")
        self._grid = InkGrid.empty() if grid is None else grid
        self._tile, self._levels = int(tile_cells), int(levels)
        self._shown: dict[tuple[int, int], int] = {}  # tile → the level whose box is visible (what Meshcat has)
        self._ink = self.DeclareVectorInputPort("ink", BasicVector(self._grid.amount.size))
        self.DeclareInitializationPublishEvent(self._create)
        self.DeclarePeriodicPublishEvent(publish_period, 0.0, self._update)

    def tile_levels(self, ink: np.ndarray) -> np.ndarray:
        """(tiles_y, tiles_x) int levels 0 … `levels` of an ink vector (ny · nx,): each tile's mean, rounded up."""
        ny, nx = self._grid.amount.shape
        t = self._tile
        amount = np.zeros((-(-ny // t) * t, -(-nx // t) * t), np.float64)
        amount[:ny, :nx] = np.asarray(ink, float).reshape(ny, nx)
        mean = amount.reshape(amount.shape[0] // t, t, amount.shape[1] // t, t).mean(axis=(1, 3))
        return np.where(mean < MIN_INK, 0, np.clip(np.ceil(mean * self._levels - 1e-9), 1, self._levels)).astype(int)

    def patch_count(self) -> int:
        """How many tiles show ink now (what the last publish sent)."""
        return sum(level > 0 for level in self._shown.values())

    def _path(self, tile: tuple[int, int], level: int) -> str:
        return f"{self._prefix}/{tile[0]}_{tile[1]}/{level}"

    def _create(self, context):
        self._meshcat.Delete(self._prefix)
        self._shown = {}
        levels = self.tile_levels(self._ink.Eval(context))
        side = self._tile * self._grid.cell
        r, g, b = (c / 255.0 for c in MARKER_RED)
        t = context.get_time()
        for tile in zip(*np.nonzero(levels)):
            tile = (int(tile[0]), int(tile[1]))
            centre = [self._grid.x0 + (tile[1] + 0.5) * side, self._grid.y0 + (tile[0] + 0.5) * side,
                      self._table_z + PATCH_THICKNESS / 2]
            for level in range(1, self._levels + 1):
                path = self._path(tile, level)
                self._meshcat.SetObject(path, Box(side, side, PATCH_THICKNESS), Rgba(r, g, b, level / self._levels))
                self._meshcat.SetTransform(path, RigidTransform(centre))
                self._meshcat.SetProperty(path, "visible", level == levels[tile], t)
            self._shown[tile] = int(levels[tile])

    def _update(self, context):
        levels = self.tile_levels(self._ink.Eval(context))
        t = context.get_time()
        for tile, shown in self._shown.items():
            level = int(levels[tile])
            if level == shown:
                continue
            if shown:
                self._meshcat.SetProperty(self._path(tile, shown), "visible", False, t)
            if level:
                self._meshcat.SetProperty(self._path(tile, level), "visible", True, t)
            self._shown[tile] = level

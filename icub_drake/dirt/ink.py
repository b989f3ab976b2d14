"""The ink field: marker ink on the table as a grid of 2 mm cells, each holding an amount in [0, 1].

Grid convention: row i, column j is the cell whose centre is (x0 + (j + ½)·cell, y0 + (i + ½)·cell) in
the root frame; ``amount`` has shape (n_rows, n_cols) = (ny, nx). 1 is a full pen line, 0 clean table.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from icub_drake.dirt.spec import Scribble

# Covers the right arm's cleanable workspace plus the sponge's reach around it (half its 13 cm width) and
# what the camera sees of the band; outside it the table is always clean. The left arm's is its mirror
# image (`grid_y`).
GRID_X = (-0.33, -0.13)
GRID_Y = (-0.06, 0.30)


def grid_y(arms=("right",)) -> tuple[float, float]:
    """The grid's y range for the working `arms`: GRID_Y for the right, its mirror for the left, both
    spanned for both."""
    ranges = {"right": GRID_Y, "left": (-GRID_Y[1], -GRID_Y[0])}
    unknown = sorted(set(arms) - set(ranges))
    if unknown or not arms:
        raise ValueError(f"arms {list(arms)!r}; expected one or both of {list(ranges)}")
    return min(ranges[a][0] for a in arms), max(ranges[a][1] for a in arms)
CELL = 0.002
_SUPERSAMPLE = 4  # rasterise at 0.5 mm, then average: the pen's edge gets partial cells


@dataclass
class InkGrid:
    """An ink field. amount (ny, nx) float32 in [0, 1]; x0, y0 the grid's lower corner; cell its size (m)."""

    amount: np.ndarray
    x0: float = GRID_X[0]
    y0: float = GRID_Y[0]
    cell: float = CELL

    @classmethod
    def empty(cls, arms=("right",)) -> "InkGrid":
        """A clean grid over the table that the working `arms` clean (`grid_y`)."""
        y0, y1 = grid_y(arms)
        nx = int(round((GRID_X[1] - GRID_X[0]) / CELL))
        ny = int(round((y1 - y0) / CELL))
        return cls(np.zeros((ny, nx), np.float32), GRID_X[0], y0)

    @property
    def shape(self) -> tuple[int, int]:
        return self.amount.shape

    def cell_centers(self) -> tuple[np.ndarray, np.ndarray]:
        """x (nx,), y (ny,) of the cell centres."""
        ny, nx = self.amount.shape
        return self.x0 + (np.arange(nx) + 0.5) * self.cell, self.y0 + (np.arange(ny) + 0.5) * self.cell

    def to_grid(self, points: np.ndarray) -> np.ndarray:
        """Continuous (col, row) coordinates (n, 2) of table points (n, 2), cell centres at integers."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        return np.stack([(p[:, 0] - self.x0) / self.cell - 0.5, (p[:, 1] - self.y0) / self.cell - 0.5], axis=1)

    def total(self) -> float:
        """Total ink, in cell units (sum of amounts)."""
        return float(self.amount.sum(dtype=np.float64))


def rasterize(scribble: Scribble, grid: InkGrid | None = None) -> InkGrid:
    """Draw the scribble's strokes with its pen width, `amount` of ink, into `grid` (new empty by default)."""
    import cv2

    grid = InkGrid.empty() if grid is None else grid
    ny, nx = grid.shape
    s = _SUPERSAMPLE
    canvas = np.zeros((ny * s, nx * s), np.uint8)
    # Fixed-point coordinates (cv2 `shift`) keep sub-pixel precision of the polyline.
    shift = 4
    thickness = max(1, int(round(scribble.width / grid.cell * s)))
    for stroke in scribble.strokes:
        rc = (grid.to_grid(stroke) + 0.5) * s - 0.5
        pts = np.round(rc * (1 << shift)).astype(np.int32).reshape(-1, 1, 2)
        cv2.polylines(canvas, [pts], isClosed=False, color=255, thickness=thickness, lineType=cv2.LINE_8, shift=shift)
    coverage = canvas.reshape(ny, s, nx, s).mean(axis=(1, 3)) * (scribble.amount / 255.0)
    grid.amount = np.maximum(grid.amount, coverage.astype(np.float32))
    return grid

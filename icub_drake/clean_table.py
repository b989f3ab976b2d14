"""Whether the right eye's image shows anything left to clean on the table: the robot's "is it clean?".

The table is white and the dirt is not: marker ink is red, lentils are brown. A pixel is dirt where its
chroma (the largest minus the smallest of R, G, B) exceeds `CHROMA`, counted only on the table's top
within the arm's reach (`REGION`, projected through the eye's model, so the bin and what lies in it, the
table's far part and the background never count). The table is `clean` when fewer than `MIN_PIXELS`
such pixels remain: a lentil 5 mm across covers 5–9 pixels at home gaze, and a pen line faded to 0.02
of its ink still shows (measured: tests/test_clean_table.py). That is far fainter than the teacher's
`systems.remaining_dirt.INK_VISIBLE` (0.2): wiping stops only when no trace is left that the 8-bit image
can tell from the white table. (Stopping at 0.2 left a median 1 % of the ink in faint traces; stopping at
0.06, 32 of 50 wipes skipped their last pass and one ended at 97.5 % with its whole scribble faded to a
few per cent, which its second and third passes took to 99.2 %.)

A table that is not plain white (a texture, a colour or coloured lights in the scenario's `appearance`)
has chroma of its own. There the check compares the image with the robot's picture of its clean table,
rendered once for the scenario: a pixel is dirt where a channel differs from it by more than `CHROMA`.
"""

from __future__ import annotations

import numpy as np

from icub_drake.config import Scenario
from icub_drake.dirt.spec import PUSHED_X_MAX, PUSHED_Y_MAX, Workspace

# The table's top the arm can clean: the passes' reach (systems.tp_gmr_trajectory_source.REACH, widened by a
# centimetre on the far and left sides) and, towards the robot and the right, as far as a sweep's
# leftovers may lie (3 mm short of the table's front edge at x = −0.15, slid along it to y 0.30).
REGION = Workspace(x=(-0.29, PUSHED_X_MAX), y=(0.02, PUSHED_Y_MAX))
# An arm's half of a both-arm table runs to the cut at y = 0: a stroke across the middle leaves a stump on
# each side that may end inside |y| < 0.02 (clean tables, plain and drawn, still show no dirt pixel there).
ARM_REGION = Workspace(x=REGION.x, y=(0.0, PUSHED_Y_MAX))
# Grey levels: the white table and its shading stay below 5 in the eye's renders; a pen line at 0.02 of
# its ink reaches 7, at 0.015 6, at 0.08 15. So anything above the table's own 4, with a level's margin.
CHROMA = 6
MIN_PIXELS = 3


def plain_white(scenario: Scenario) -> bool:
    """Whether the scenario's table is the model's white under white light (no texture, colour or tint)."""
    a = scenario.appearance
    return not (a.table_texture or a.table_color or any(light.color != [1.0, 1.0, 1.0] for light in a.lights))


class CleanTableCheck:
    """``check(image)`` → True when the image (240, 320, 3) uint8 shows no dirt on the table in reach;
    ``check.dirt_pixels(image)`` the count it decides on. Built once per scenario (the region's mask)."""

    def __init__(self, scenario: Scenario, region: Workspace = REGION):
        import cv2

        from icub_drake.demonstrations.overlay import table_to_pixels

        c = scenario.camera
        (x0, x1), (y0, y1) = region.x, region.y
        s = np.linspace(0.0, 1.0, 60)
        # The outline sampled densely: lens distortion bends the rectangle's sides.
        outline = np.r_[np.c_[x0 + (x1 - x0) * s, np.full_like(s, y0)], np.c_[np.full_like(s, x1), y0 + (y1 - y0) * s],
                        np.c_[x1 - (x1 - x0) * s, np.full_like(s, y1)], np.c_[np.full_like(s, x0), y1 - (y1 - y0) * s]]
        pixels = np.round(table_to_pixels(outline, scenario)).astype(np.int32)
        self.mask = np.zeros((c.height, c.width), np.uint8)
        cv2.fillPoly(self.mask, [pixels.reshape(-1, 1, 2)], 1)
        self.mask = self.mask.astype(bool)
        self.reference = None  # the clean table's image, where the table is not white under white light
        if not plain_white(scenario):
            from icub_drake.eye_view import EyeView

            self.reference = EyeView(scenario, lentil_pool=0).render(None).astype(np.int16)

    def dirt_pixels(self, image: np.ndarray) -> int:
        image = np.asarray(image)
        if image.shape != (*self.mask.shape, 3):
            raise ValueError(f"image has shape {image.shape}; expected {(*self.mask.shape, 3)} RGB")
        if self.reference is not None:
            differs = np.abs(image.astype(np.int16) - self.reference).max(axis=2) > CHROMA
            return int(np.count_nonzero(differs & self.mask))
        chroma = image.max(axis=2).astype(np.int16) - image.min(axis=2).astype(np.int16)
        return int(np.count_nonzero((chroma > CHROMA) & self.mask))

    def __call__(self, image: np.ndarray) -> bool:
        return self.dirt_pixels(image) < MIN_PIXELS


class ArmCleanCheck:
    """``check(image)`` → True when arm `side`'s half of a both-arm station's table shows no dirt: the
    default scenario's `CleanTableCheck` of the arm's view (`CanonicalView.of(scenario, side=side)`, the
    left half mirrored to where the default head sees the right arm's side), over the half up to the cut
    (`ARM_REGION`). On a table that is not plain white the clean reference is the arm's view of the
    scenario's own clean table."""

    def __init__(self, scenario: Scenario, side: str):
        from icub_drake.perception.canonical_view import CanonicalView

        self.view = CanonicalView.of(scenario, side=side)
        self.check = CleanTableCheck(Scenario(), ARM_REGION)
        if not plain_white(scenario):
            from icub_drake.eye_view import EyeView

            self.check.reference = self.view(EyeView(scenario, lentil_pool=0).render(None)).astype(np.int16)

    def dirt_pixels(self, image: np.ndarray) -> int:
        return self.check.dirt_pixels(self.view(image))

    def __call__(self, image: np.ndarray) -> bool:
        return self.check(self.view(image))

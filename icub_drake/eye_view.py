"""`EyeView`: what the right eye sees of a dirty table with the arms raised at home, as one call.

For data sets: the station is built once (with a pool of parked lentil bodies) and each dirt spec is a
new state of the same context, so an image costs one render, not a rebuild.
"""

from __future__ import annotations

import numpy as np

from icub_drake.config import Scenario, load_scenario
from icub_drake.dirt.ink import InkGrid, rasterize
from icub_drake.dirt.spec import DirtSpec
from icub_drake.station import build_station, set_dirt

LENTIL_POOL = 60  # the samplers put at most 60 lentils on the table


class EyeView:
    """Renders the right-eye image (240, 320, 3) uint8 of a dirt spec, the arms at home, nothing moving."""

    def __init__(self, scenario: Scenario | None = None, lentil_pool: int = LENTIL_POOL):
        self.scenario = load_scenario() if scenario is None else scenario
        self.station = build_station(self.scenario, lentils=lentil_pool)
        diagram = self.station.diagram
        self.context = diagram.CreateDefaultContext()
        for side in self.station.robot.arms:
            diagram.GetInputPort(f"{side}_arm.position_commanded").FixValue(self.context, self.station.arm_home(side))
            diagram.GetInputPort(f"{side}_arm.torque_feedforward").FixValue(self.context, np.zeros(7))
        self._rgb = diagram.GetOutputPort("camera.rgb_image")

    def render(self, spec: DirtSpec | None) -> np.ndarray:
        """The image of the table holding `spec` (None: a clean table)."""
        set_dirt(self.station, self.context, spec)
        return np.ascontiguousarray(self._rgb.Eval(self.context).data[:, :, :3])

    def render_parts(self, parts) -> np.ndarray:
        """The image of the table holding every spec of `parts` (one task; None entries are clean), each
        scribble drawn with its own pen: a partly wiped half of the table beside a fresh one, which one
        spec (one pen) cannot hold. Lentils and binned lentils are all put down."""
        parts = [p for p in parts if p is not None]
        tasks = {p.task for p in parts}
        if len(tasks) > 1:
            raise ValueError(f"parts of tasks {sorted(tasks)}; expected one task")
        lentils = [p.lentils for p in parts if p.lentils is not None]
        binned = [p.binned for p in parts if p.binned is not None and len(p.binned)]
        set_dirt(self.station, self.context, DirtSpec("sweep", lentils=np.concatenate(lentils),
                                                      binned=np.concatenate(binned) if binned else None) if lentils else None)
        grid = InkGrid.empty(self.scenario.arms)
        for p in parts:
            if p.scribble is not None:
                rasterize(p.scribble, grid)  # each part's ink where it is the most (`rasterize` keeps the maximum)
        self.station.table_dirt.set_ink(self.station.table_dirt.GetMyMutableContextFromRoot(self.context), grid)
        return np.ascontiguousarray(self._rgb.Eval(self.context).data[:, :, :3])

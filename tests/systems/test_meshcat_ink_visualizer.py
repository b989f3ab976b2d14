"""MeshcatInkVisualizer alone (FixValue, a real Meshcat): tiles fade level by level and the recording keeps it."""

import numpy as np
import pytest
from meshcat_replay import animated_property, shown_at
from pydrake.geometry import Meshcat
from pydrake.systems.analysis import Simulator

from icub_drake.dirt.ink import InkGrid
from icub_drake.systems.meshcat_ink_visualizer import MeshcatInkVisualizer

TABLE_Z = -0.03


@pytest.fixture(scope="module")
def meshcat():
    return Meshcat()


def ink_block(amount: float, rows=slice(0, 10), cols=slice(0, 15)) -> np.ndarray:
    grid = InkGrid.empty()
    grid.amount[rows, cols] = amount  # 2 × 3 tiles of 5 × 5 cells
    return grid.amount.ravel().astype(float)


def test_levels_are_each_tiles_mean_rounded_up_and_specks_show_none(meshcat):
    system = MeshcatInkVisualizer(meshcat, TABLE_Z)
    levels = system.tile_levels(ink_block(0.5, cols=slice(0, 5)) + ink_block(1.0, cols=slice(5, 10)))
    assert levels.shape == (36, 20)
    assert levels[0, 0] == levels[1, 0] == 2 and levels[0, 1] == levels[1, 1] == 4 and levels[:, 2:].sum() == 0
    stroke = ink_block(0.0)
    stroke.reshape(180, 100)[0, 0:5] = 1.0  # a thin stroke along one row of a tile: a fifth of it
    stroke.reshape(180, 100)[5, 5:10] = 0.05  # a speck that a wipe left: a hundredth
    assert system.tile_levels(stroke)[0, 0] == 1 and system.tile_levels(stroke)[1, 1] == 0


def test_bad_settings_are_refused(meshcat):
    with pytest.raises(ValueError, match="tile_cells = 0"):
        MeshcatInkVisualizer(meshcat, TABLE_Z, tile_cells=0)


def test_a_wipe_fades_the_patches_and_the_recording_keeps_it(meshcat):
    system = MeshcatInkVisualizer(meshcat, TABLE_Z, publish_period=0.1, prefix="/test/ink")
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    port = system.GetInputPort("ink")
    port.FixValue(context, ink_block(1.0))
    meshcat.StartRecording(10.0, False)
    simulator.Initialize()
    assert system.patch_count() == 6 and meshcat.HasPath("/test/ink/0_0/4") and not meshcat.HasPath("/test/ink/2_0/4")
    simulator.AdvanceTo(0.25)
    port.FixValue(context, ink_block(0.5))
    simulator.AdvanceTo(0.55)
    port.FixValue(context, ink_block(0.0))
    simulator.AdvanceTo(0.85)
    assert system.patch_count() == 0
    meshcat.StopRecording()
    meshcat.PublishRecording()
    tracks = animated_property(meshcat.StaticHtml(), "/test/ink")
    assert len(tracks) == 6 * 4  # every level's box of every tile with ink
    assert shown_at(tracks, 0.0) == 6 and shown_at(tracks, 0.45) == 6 and shown_at(tracks, 0.8) == 0
    full = {path for path in tracks if path.endswith("/4")}
    half = {path for path in tracks if path.endswith("/2")}
    assert shown_at({p: tracks[p] for p in full}, 0.0) == 6 and shown_at({p: tracks[p] for p in full}, 0.45) == 0
    assert shown_at({p: tracks[p] for p in half}, 0.45) == 6
    meshcat.Delete("/test")
    meshcat.DeleteRecording()

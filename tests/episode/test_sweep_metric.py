"""The sweep's figure, lentils in the bin (`episode.lentil_places`), and a short sweep episode that bins some."""

import numpy as np
import pytest

from icub_drake.dirt.spec import DirtSpec
from icub_drake.episode import lentil_places
from icub_drake.estimators import make_estimator
from icub_drake.robot.pass_plan import PassTiming
from icub_drake.simulate import load_models, simulate_episode
from icub_drake.station import BIN_DEPTH, bin_inside

SHORT = PassTiming(look=0.2, approach=1.5, descend=0.6, lift=0.4, ret=1.0, max_path=2.0)


def test_a_lentil_counts_in_the_bin_only_inside_it_below_its_rim(scenario):
    (x0, x1), (y0, y1) = bin_inside(scenario)
    bx, by, bz = scenario.bin.xyz
    table_x, _, table_z = scenario.table.xyz
    places = {
        "bin floor": ([bx, by, bz - BIN_DEPTH + 0.002], True, False),
        "bin, far right end": ([bx, y1 - 0.003, bz - BIN_DEPTH + 0.002], True, False),
        "above the rim": ([bx, by, bz + 0.02], False, False),
        "beside the bin, on the floor": ([bx, y1 + 0.05, bz - BIN_DEPTH + 0.002], False, False),
        "on the table": ([-0.22, 0.12, table_z + 0.001], False, True),
        "on the table's front edge": ([table_x - 0.002, 0.12, table_z + 0.001], False, True),
        "past the edge, still above the rim": ([table_x + 0.01, 0.12, table_z - 0.002], False, False),
        "past the edge, below the rim, over the bin": ([table_x + 0.01, 0.12, table_z - 0.02], True, False),
        "on the table, far left": ([-0.22, y0 - 0.1, table_z + 0.001], False, True),
    }
    p = np.array([v[0] for v in places.values()])
    in_bin, on_table = lentil_places(p, scenario)
    for (name, (_, want_bin, want_table)), got_bin, got_table in zip(places.items(), in_bin, on_table):
        assert (got_bin, got_table) == (want_bin, want_table), name
    assert x0 < bx < x1


def test_a_short_sweep_of_lentils_at_the_edge_bins_them(scenario):
    lentils = np.array([[-0.20, 0.19], [-0.20, 0.21], [-0.195, 0.20], [-0.205, 0.20]])
    estimator, uses_dirt = make_estimator("truth", "sweep", scenario, 0)
    metrics = simulate_episode(scenario, DirtSpec("sweep", lentils=lentils), estimator, uses_dirt, load_models(),
                               passes=1, timing=SHORT, progress=False, video=False, replay=False)
    assert metrics["status"] == "complete" and metrics["task_predicted"] == ["sweep"]
    assert metrics["passes"][0]["lentils_in_bin_fraction"] >= 0.5, metrics["passes"][0]
    assert metrics["passes"][0]["lentils_off_table_fraction"] == 0.0

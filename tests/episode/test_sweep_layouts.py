"""Sweeps that used to diverge, and hand-made layouts unlike the sampler's clusters (slow: full 3-pass
episodes with the shipped estimator, about a minute each)."""

from pathlib import Path

import numpy as np
import pytest

from icub_drake.dirt.sampling import sample_lentils
from icub_drake.dirt.spec import load_dirt_spec
from icub_drake.estimators import make_estimator
from icub_drake.simulate import DEFAULT_CHECKPOINT, DEFAULT_TPGMM, load_models, simulate_episode

pytestmark = [pytest.mark.slow, pytest.mark.skipif(not (DEFAULT_TPGMM.is_file() and DEFAULT_CHECKPOINT.is_file()),
                                                   reason="the shipped estimator and TP-GMMs are not here")]


@pytest.mark.parametrize("seed", [1, 36, 44])
def test_the_sweeps_that_diverged_complete(scenario, seed):
    # With the lentils' 100x disc inertia these three campaign episodes (CNN frames) ended in "the plant
    # state is not finite": a lentil's spin grew without bound (docs/2026-12-17-sweeping-over-the-edge.md).
    estimator, uses_dirt = make_estimator("cnn", "sweep", scenario, seed)
    # The compact clusters these seeds drew when they diverged (the sampler drew nothing else then).
    spec = sample_lentils(np.random.default_rng(seed), layout="clusters")
    metrics = simulate_episode(scenario, spec, estimator, uses_dirt,
                               load_models(), passes=3, seed=seed, progress=False, video=False, replay=False)
    assert metrics["status"] == "complete" and len(metrics["passes"]) == 3
    assert max(p["max_contact_force_N"] for p in metrics["passes"]) <= 20.0


LAYOUTS = Path(__file__).resolve().parents[1] / "data" / "layouts"
# In the bin after 3 passes with the shipped estimator, at least the target, for every layout (one episode
# each, seed 1; benchmarks/sweep_layouts.md: corners 95 %, the others 100 %). A sweep's outcome moves by
# points with the CPU's last digits, and the corners' by tens of points when its lentils move by
# millimetres: 50-100 % over six jittered copies.
FLOOR = 0.9


@pytest.mark.parametrize("layout", sorted(p.stem for p in LAYOUTS.glob("*.json")))
def test_hand_made_layouts_are_swept(scenario, layout):
    spec = load_dirt_spec(LAYOUTS / f"{layout}.json")
    estimator, uses_dirt = make_estimator("cnn", "sweep", scenario, 1)
    metrics = simulate_episode(scenario, spec, estimator, uses_dirt, load_models(), passes=3, seed=1,
                               progress=False, video=False, replay=False)
    assert metrics["status"] == "complete"
    in_bin = metrics["passes"][-1]["lentils_in_bin_fraction"]
    assert in_bin >= FLOOR, (layout, [p["lentils_in_bin_fraction"] for p in metrics["passes"]])
    assert max(p["lentils_off_table_fraction"] for p in metrics["passes"]) <= 0.03

"""Sweeps that used to diverge, and hand-made layouts unlike the sampler's clusters (slow: full 3-pass
episodes with the shipped estimator, about a minute each)."""

import numpy as np
import pytest

from icub_drake.dirt.sampling import sample_dirt
from icub_drake.simulate import DEFAULT_CHECKPOINT, DEFAULT_TPGMM, load_models, make_estimator, simulate_episode

pytestmark = [pytest.mark.slow, pytest.mark.skipif(not (DEFAULT_TPGMM.is_file() and DEFAULT_CHECKPOINT.is_file()),
                                                   reason="the shipped estimator and TP-GMMs are not here")]


@pytest.mark.parametrize("seed", [1, 36, 44])
def test_the_sweeps_that_diverged_complete(scenario, seed):
    # With the lentils' 100x disc inertia these three campaign episodes (CNN frames) ended in "the plant
    # state is not finite": a lentil's spin grew without bound (docs/2026-12-17-sweeping-over-the-edge.md).
    estimator, uses_dirt = make_estimator("cnn", "sweep", scenario, seed)
    metrics = simulate_episode(scenario, sample_dirt(np.random.default_rng(seed), "sweep"), estimator, uses_dirt,
                               load_models(), passes=3, seed=seed, progress=False, video=False, replay=False)
    assert metrics["status"] == "complete" and len(metrics["passes"]) == 3
    assert max(p["max_contact_force_N"] for p in metrics["passes"]) <= 20.0

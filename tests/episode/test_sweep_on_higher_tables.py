"""A sweep on a table 3 cm higher than the default, the torso leaned back, meets the closed-loop targets
(slow: about a minute per episode). Upright, the same seed's first pass lagged its set-point by 61 mm."""

import numpy as np
import pytest

from icub_drake.appearance import moved
from icub_drake.dirt.sampling import sample_dirt
from icub_drake.estimators import make_estimator
from icub_drake.simulate import DEFAULT_CHECKPOINT, DEFAULT_TPGMM, load_models, simulate_episode

pytestmark = [pytest.mark.slow, pytest.mark.skipif(not (DEFAULT_TPGMM.is_file() and DEFAULT_CHECKPOINT.is_file()),
                                                   reason="the shipped models are not there")]


@pytest.mark.parametrize("frames", ["truth", "cnn"])
def test_a_sweep_on_a_table_three_centimetres_higher_meets_the_targets(scenario, frames):
    higher = moved(scenario, table_dz_m=0.03)
    seed = 1
    estimator, uses_dirt = make_estimator(frames, "sweep", higher, seed)
    m = simulate_episode(higher, sample_dirt(np.random.default_rng(seed), "sweep"), estimator, uses_dirt,
                         load_models(), passes=3, seed=seed, progress=False)
    assert m["status"] == "complete" and len(m["passes"]) == 3
    assert max(p["tracking_error_rms_m"] for p in m["passes"]) <= 0.005
    assert max(p["max_contact_force_N"] for p in m["passes"]) <= 20.0
    assert sum(p["arm_table_contact_samples"] for p in m["passes"]) == 0
    assert m["passes"][-1]["lentils_in_bin_fraction"] >= 0.90

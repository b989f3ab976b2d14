"""Full 3-pass episodes on fixed seeds against the issue's targets (slow: minutes each).

Ground-truth frames isolate control from perception; the CNN variant runs with the shipped estimator.
Targets: wipe ≥ 95 % ink removed after 3 passes (≥ 70 % after pass 1); sweep ≥ 90 % lentils in the bin,
≤ 5 % knocked off elsewhere; peak force ≤ 20 N; no arm–table contact; tracking RMS ≤ 5 mm in contact.
"""

import numpy as np
import pytest

from icub_drake.dirt.sampling import sample_dirt
from icub_drake.simulate import DEFAULT_CHECKPOINT, DEFAULT_TPGMM, load_models, make_estimator, simulate_episode

pytestmark = [pytest.mark.slow, pytest.mark.skipif(not DEFAULT_TPGMM.is_file(), reason=f"{DEFAULT_TPGMM} not shipped")]


def check(metrics, task):
    passes = metrics["passes"]
    assert len(passes) == 3 and metrics["status"] == "complete"
    for p in passes:
        assert p["max_contact_force_N"] <= 20.0
        assert p["arm_table_contact_samples"] == 0
        assert p["tracking_error_rms_m"] <= 0.005
    if task == "wipe":
        assert passes[0]["ink_removed_fraction"] >= 0.70
        assert passes[-1]["ink_removed_fraction"] >= 0.95
    else:
        assert passes[-1]["lentils_in_bin_fraction"] >= 0.90
        assert passes[-1]["lentils_off_table_fraction"] <= 0.05


# Sweeping misses its targets (README, "Closed loop"): the teacher's multi-lane sweeps lift the sponge
# inside the contact span, and the TP-GMM's mean path blends lifts and strokes. Kept as a known failure
# that reports when it starts to pass.
SWEEP_SHORT = pytest.mark.xfail(reason="sweeping reaches 44-69 % of lentils in the bin, target 90 %", strict=False)


@pytest.mark.parametrize("task, seed", [("wipe", 101), pytest.param("sweep", 102, marks=SWEEP_SHORT)])
def test_three_passes_with_ground_truth_frames_meet_the_targets(scenario, task, seed):
    estimator, uses_dirt = make_estimator("truth", task, scenario, seed)
    metrics = simulate_episode(scenario, sample_dirt(np.random.default_rng(seed), task), estimator, uses_dirt,
                               load_models(), passes=3, seed=seed, progress=False)
    check(metrics, task)


@pytest.mark.skipif(not DEFAULT_CHECKPOINT.is_file(), reason=f"{DEFAULT_CHECKPOINT} not shipped")
@pytest.mark.parametrize("task, seed", [("wipe", 103), pytest.param("sweep", 104, marks=SWEEP_SHORT)])
def test_three_passes_with_the_shipped_cnn_meet_the_targets(scenario, task, seed):
    estimator, uses_dirt = make_estimator("cnn", task, scenario, seed)
    metrics = simulate_episode(scenario, sample_dirt(np.random.default_rng(seed), task), estimator, uses_dirt,
                               load_models(), passes=3, seed=seed, progress=False)
    assert metrics["task_predicted"] == [task] * 3
    check(metrics, task)

"""Full 3-pass episodes on fixed seeds against the project's closed-loop targets (slow: about a minute per episode).

The targets are medians over episodes: wipe ≥ 95 % ink removed after 3 passes (≥ 70 % after pass 1);
sweep ≥ 90 % lentils in the bin, ≤ 5 % knocked off elsewhere; tracking RMS ≤ 5 mm in contact; and for
every episode peak force ≤ 20 N and no arm–table contact. Ground-truth frames isolate control from
perception; the CNN variant runs with the shipped estimator.
"""

import numpy as np
import pytest

from icub_drake.dirt.sampling import sample_dirt
from icub_drake.estimators import make_estimator
from icub_drake.simulate import DEFAULT_CHECKPOINT, DEFAULT_TPGMM, load_models, simulate_episode

pytestmark = [pytest.mark.slow, pytest.mark.skipif(not DEFAULT_TPGMM.is_file(), reason=f"{DEFAULT_TPGMM} not shipped")]

# The ground-truth seeds below are those the first default's softer arm failed on (models/scenarios/
# soft_arm.yaml: wipe tracking 4.6 / 5.2 / 5.4 mm on 101-103, sweep 102 short of 90 %); the CNN's sweep
# seed 104 ended at 60 % with the sliding teacher's networks and passes since the sweeps go over the edge.
# A sweep episode is one draw: its last digits, and with them its lentils, differ between CPUs (SD ~6
# points after pass 3, experiments/sweeping/sweep_chaos.md); on one machine it repeats exactly.
_RUNS: dict = {}


def episodes(scenario, frames, task, seeds):
    """The episodes of `seeds`, run once per module."""
    key = (scenario.name, frames, task, tuple(seeds))
    if key in _RUNS:
        return _RUNS[key]
    runs = []
    for seed in seeds:
        estimator, uses_dirt = make_estimator(frames, task, scenario, seed)
        runs.append(simulate_episode(scenario, sample_dirt(np.random.default_rng(seed), task), estimator, uses_dirt,
                                     load_models(), passes=3, seed=seed, progress=False))
    _RUNS[key] = runs
    return runs


def check(runs, task):
    assert all(m["status"] == "complete" and len(m["passes"]) == 3 for m in runs)
    passes = [p for m in runs for p in m["passes"]]
    assert max(p["max_contact_force_N"] for p in passes) <= 20.0
    assert sum(p["arm_table_contact_samples"] for p in passes) == 0
    assert np.median([max(p["tracking_error_rms_m"] for p in m["passes"]) for m in runs]) <= 0.005
    if task == "wipe":
        assert np.median([m["passes"][0]["ink_removed_fraction"] for m in runs]) >= 0.70
        assert np.median([m["passes"][-1]["ink_removed_fraction"] for m in runs]) >= 0.95
    else:
        assert np.median([m["passes"][-1]["lentils_in_bin_fraction"] for m in runs]) >= 0.90
        assert np.median([m["passes"][-1]["lentils_off_table_fraction"] for m in runs]) <= 0.05


@pytest.mark.parametrize("task, seeds", [("wipe", (101, 102, 103)), ("sweep", (102,))])
def test_three_passes_with_ground_truth_frames_meet_the_targets(scenario, task, seeds):
    check(episodes(scenario, "truth", task, seeds), task)


@pytest.mark.skipif(not DEFAULT_CHECKPOINT.is_file(), reason=f"{DEFAULT_CHECKPOINT} not shipped")
@pytest.mark.parametrize("task, seeds", [("wipe", (103,)), ("sweep", (104,))])
def test_three_passes_with_the_shipped_cnn_meet_the_targets(scenario, task, seeds):
    runs = episodes(scenario, "cnn", task, seeds)
    # Every look reads the task, except one that sees the table clean and skips its pass ("none").
    assert all(m["task_predicted"][0] == task and set(m["task_predicted"]) <= {task, "none"} for m in runs)
    check(runs, task)

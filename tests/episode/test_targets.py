"""Full 3-pass episodes on fixed seeds against issue 6's targets (slow: about a minute per episode).

The targets are medians over episodes: wipe ≥ 95 % ink removed after 3 passes (≥ 70 % after pass 1);
sweep ≥ 90 % lentils in the bin, ≤ 5 % knocked off elsewhere; tracking RMS ≤ 5 mm in contact; and for
every episode peak force ≤ 20 N and no arm–table contact. Ground-truth frames isolate control from
perception; the CNN variant runs with the shipped estimator.
"""

import numpy as np
import pytest

from icub_drake.config import load_scenario
from icub_drake.dirt.sampling import sample_dirt
from icub_drake.simulate import DEFAULT_CHECKPOINT, DEFAULT_TPGMM, load_models, make_estimator, simulate_episode

pytestmark = [pytest.mark.slow, pytest.mark.skipif(not DEFAULT_TPGMM.is_file(), reason=f"{DEFAULT_TPGMM} not shipped")]

# Sweeping misses its targets (README, "Closed loop"; benchmarks/sweep_diagnosis.py): near the table edge
# the arm can only hold the flat sponge turned by 60-70°, so it ploughs lentils sideways instead of into
# the bin, and it lands on the lentils farthest from the robot. Kept as known failures that report when
# they start to pass.
SWEEP_SHORT = pytest.mark.xfail(reason="sweeping: lentils in the bin below the 90 % target", strict=False)
# With the three-stroke wipes of data set v2 the worst pass's tracking RMS on these seeds is 4.6, 5.2 and
# 5.4 mm (median 5.2 > 5 mm; the check stops there). Over the 50-seed campaign the median is
# 4.21 mm (truth) and 4.87 mm (cnn), the worst 5.9 mm (README): not analysed yet.
TRUTH_WIPE_TRACKING = pytest.mark.xfail(reason="tracking: worst-pass RMS median 5.2 mm on seeds 101-103", strict=False)
_RUNS: dict = {}


def episodes(scenario, frames, task, seeds):
    """The episodes of `seeds`, run once per module (the CNN's target and tracking tests share them)."""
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


def check(runs, task, tracking: bool = True):
    assert all(m["status"] == "complete" and len(m["passes"]) == 3 for m in runs)
    passes = [p for m in runs for p in m["passes"]]
    assert max(p["max_contact_force_N"] for p in passes) <= 20.0
    assert sum(p["arm_table_contact_samples"] for p in passes) == 0
    if tracking:
        check_tracking(runs)
    if task == "wipe":
        assert np.median([m["passes"][0]["ink_removed_fraction"] for m in runs]) >= 0.70
        assert np.median([m["passes"][-1]["ink_removed_fraction"] for m in runs]) >= 0.95
    else:
        assert np.median([m["passes"][-1]["lentils_in_bin_fraction"] for m in runs]) >= 0.90
        assert np.median([m["passes"][-1]["lentils_off_table_fraction"] for m in runs]) <= 0.05


def check_tracking(runs):
    assert np.median([max(p["tracking_error_rms_m"] for p in m["passes"]) for m in runs]) <= 0.005


@pytest.mark.parametrize("task, seeds", [pytest.param("wipe", (101, 102, 103), marks=TRUTH_WIPE_TRACKING),
                                         pytest.param("sweep", (102,), marks=SWEEP_SHORT)])
def test_three_passes_with_ground_truth_frames_meet_the_targets(scenario, task, seeds):
    check(episodes(scenario, "truth", task, seeds), task)


@pytest.mark.skipif(not DEFAULT_CHECKPOINT.is_file(), reason=f"{DEFAULT_CHECKPOINT} not shipped")
@pytest.mark.parametrize("task, seeds", [("wipe", (103,)), pytest.param("sweep", (104,), marks=SWEEP_SHORT)])
def test_three_passes_with_the_shipped_cnn_meet_the_targets(scenario, task, seeds):
    runs = episodes(scenario, "cnn", task, seeds)
    assert all(m["task_predicted"] == [task] * 3 for m in runs)
    check(runs, task, tracking=task != "wipe")


@pytest.mark.skipif(not DEFAULT_CHECKPOINT.is_file(), reason=f"{DEFAULT_CHECKPOINT} not shipped")
def test_wipes_with_the_shipped_cnn_track_within_5_mm(scenario):
    # Its own test, on the episode the CNN test above runs: the worst pass's RMS on seed 103 sits near the
    # target and moves with the estimator's frames (v3's network: within 5 mm; v4's: 5.09 mm, a known
    # failure then; v5's: 4.82 mm).
    check_tracking(episodes(scenario, "cnn", "wipe", (103,)))


@pytest.mark.parametrize("task, seeds", [("wipe", (101, 102, 103)), ("sweep", (102,))])
def test_the_stiff_arm_meets_the_targets_with_ground_truth_frames(task, seeds):
    # The default's known failures above, with the arm of models/scenarios/stiff_arm.yaml (PD gains x2,
    # the wrist's placeholder joint damping moved into its PD; BENCHMARKS.md "stiff_arm").
    check(episodes(load_scenario("stiff_arm"), "truth", task, seeds), task)

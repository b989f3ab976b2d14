"""Hand-made whole-table tables (tests/data/whole_table/*.json: the left half, across the middle, both
halves; a scribble and lentils each) cleaned by both arms with the shipped estimator, and (slow) the arm
contacts counted where the two arms' paths are made to cross."""

from pathlib import Path

import numpy as np
import pytest

from icub_drake.campaign.summary import SUCCESS_THRESHOLD
from icub_drake.config import DEFAULT_TPGMM, WHOLE_TABLE_CHECKPOINT, load_scenario
from icub_drake.dirt.spec import DirtSpec, Scribble, load_dirt_spec
from icub_drake.dirt.whole_table import WHOLE_TABLE, split

LAYOUTS = Path(__file__).resolve().parents[1] / "data" / "whole_table"
NAMES = sorted(p.stem for p in LAYOUTS.glob("*.json"))
SHIPPED = pytest.mark.skipif(not (DEFAULT_TPGMM.is_file() and WHOLE_TABLE_CHECKPOINT.is_file()),
                             reason="the shipped estimator and TP-GMMs are not here")


def test_the_layouts_lie_where_they_say():
    """Each layout's ``meta.placement`` is where its dirt lies: all on the left half, across the middle
    (a stroke or a line spanning y = 0) or on both halves; a scribble and lentils for each."""
    seen = set()
    for name in NAMES:
        spec = load_dirt_spec(LAYOUTS / f"{name}.json", WHOLE_TABLE)
        placement = spec.meta["placement"]
        seen.add((spec.task, placement))
        halves = split(spec)
        y = spec.points()[:, 1]
        if placement == "left":
            assert halves["right"] is None and (y < -0.03).all(), name  # out of the right arm's side
        elif placement == "middle":
            spans = [s for s in (spec.scribble.strokes if spec.task == "wipe" else [spec.lentils])
                     if s[:, 1].min() < 0 < s[:, 1].max()]
            assert spans and halves["right"] is not None and halves["left"] is not None, name
        else:
            assert placement == "both", name
            assert (y > 0.03).any() and (y < -0.03).any() and not (np.abs(y) < 0.03).any(), name
    assert seen == {(task, p) for task in ("wipe", "sweep") for p in ("left", "middle", "both")}


@pytest.mark.slow
@SHIPPED
@pytest.mark.parametrize("name", NAMES)
def test_a_hand_made_whole_table_is_cleaned_by_both_arms(name):
    """3 passes with the shipped CNN (the whole table's network), seed 1: at least the success target
    cleaned (95 % of the ink, 90 % of the lentils in the bin), complete, the arms never touching. One episode
    each, about 1-2 minutes; each prints its figures (pytest -s). The wave across the middle: 89.8 / 99.0 /
    99.2 % of the ink (v14, the right arm's network: 78.2 / 92.3 / 94.2 %, its frames 6-7 cm past the
    stroke's ends; the teacher's frames 93.4 / 99.3 / 99.4 %)."""
    import icub_drake

    path = LAYOUTS / f"{name}.json"
    task = load_dirt_spec(path, WHOLE_TABLE).task
    result = icub_drake.run_episode(task, seed=1, frames="cnn", passes=3, scenario="both_arms", dirt=str(path),
                                    video=False, replay=False)
    contacts = [p["arm_contacts"] for p in result.metrics["passes"]]
    print(f"\n{name}: cleaned {[round(c, 4) for c in result.cleaned]}, tasks {result.task_predicted}, "
          f"arm contacts {contacts}, status {result.status}")
    assert result.status == "complete"
    assert result.cleaned[-1] >= SUCCESS_THRESHOLD[task], (name, result.cleaned, result.task_predicted)
    assert contacts == [0, 0, 0]
    if task == "sweep":
        assert max(p["lentils_off_table_fraction"] for p in result.metrics["passes"]) <= 0.03


# Both arms handed the same frames beside the middle, each in its own frame: their wipes run side by side
# 3 to 10 cm either side of y = 0, their sponges (13 cm long) within reach of each other.
NEAR_THE_MIDDLE = np.array([[-0.25, 0.03, 1.2], [-0.22, 0.06, 1.0], [-0.21, 0.10, 1.4]])


def _one_pass(**clearance) -> dict:
    """One pass of both arms on `NEAR_THE_MIDDLE`, `clearance` the ``arms_clearance`` (none: the default)."""
    from pydrake.systems.analysis import Simulator

    from icub_drake.episode import build_episode, run_pass, watch_for_divergence
    from icub_drake.estimators import BlindEstimator
    from icub_drake.robot.pass_plan import PassTiming
    from icub_drake.simulate import load_models

    both = load_scenario("both_arms")
    spec = DirtSpec("wipe", scribble=Scribble((np.array([[-0.23, -0.05], [-0.23, 0.05]]),), 0.006))
    blind = {side: BlindEstimator("wipe", NEAR_THE_MIDDLE) for side in both.arms}
    # These frames' path takes the shortest slot, 1.5 s: turns of that length keep the pass at 16.7 s, not 23.7.
    episode = build_episode(both, spec, blind, load_models(), skip_clean=False,
                            timing=PassTiming(max_path=1.5), **clearance)
    simulator = Simulator(episode.diagram, episode.context)
    watch_for_divergence(episode, simulator)
    simulator.Initialize()
    return run_pass(episode, simulator, 0)


@pytest.mark.slow
def test_arms_made_to_cross_are_seen_touching_and_the_clearance_keeps_them_apart():
    """With no clearance both arms wipe beside the middle at once and Drake's contact results see them
    touch (`arm_contacts` counts the samples); with the default clearance the same frames never touch.
    About 30 s: two passes of 16.7 s simulated."""
    crossed = _one_pass(arms_clearance=0.0)
    arms = crossed["arms"]
    assert not arms["right"]["skipped"] and not arms["left"]["skipped"]
    assert arms["left"]["started_s"] == arms["right"]["started_s"]  # clearance 0: always at once
    assert crossed["arm_contacts"] > 0
    apart = _one_pass()
    assert not apart["arms"]["left"]["skipped"] and apart["arm_contacts"] == 0

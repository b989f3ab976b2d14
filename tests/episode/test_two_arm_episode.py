"""The episode where both arms work (models/scenarios/both_arms.yaml): its wiring, each arm's estimator and
half of the dirt, the lentils woken by either sponge, and (slow) whole episodes on left, middle and both-sided
tables."""

import numpy as np
import pytest
from pydrake.math import RigidTransform

from icub_drake.config import load_scenario
from icub_drake.dirt.spec import DirtSpec, Scribble
from icub_drake.dirt.whole_table import sample_whole_table
from icub_drake.episode import build_episode
from icub_drake.estimators import ArmDirt, BlindEstimator, make_estimator
from icub_drake.lentil_rest import LentilRest
from icub_drake.simulate import load_models
from icub_drake.station import build_station, sponge_face_frame

FRAMES = np.array([[-0.25, 0.08, 1.2], [-0.22, 0.13, 1.0], [-0.21, 0.19, 1.4]])


@pytest.fixture(scope="module")
def both():
    return load_scenario("both_arms")


def test_each_working_arm_gets_its_chain_and_its_ports(both):
    spec = sample_whole_table(np.random.default_rng(4), "wipe", "both")
    blind = {side: BlindEstimator("wipe", FRAMES) for side in both.arms}
    episode = build_episode(both, spec, blind, load_models(), skip_clean=False)
    assert list(episode.chains) == ["right", "left"]
    names = {episode.diagram.get_output_port(i).get_name() for i in range(episode.diagram.num_output_ports())}
    for prefix in ("", "left_"):
        assert {f"{prefix}frame_estimator.task_frames", f"{prefix}trajectory_source.planned_path"} <= names
    assert episode.timing.period == pytest.approx(23.7)  # two turns: look 0.5 + 2 × 11.6 s
    assert len(episode.arm_geometries["right"]) == len(episode.arm_geometries["left"]) == 6
    with pytest.raises(ValueError, match=r"estimators for arms \['right'\]; scenario 'both_arms' works arms \['right', 'left'\]"):
        build_episode(both, spec, BlindEstimator("wipe", FRAMES), load_models())


def test_make_estimator_gives_each_arm_its_own(both):
    estimators, uses_dirt = make_estimator("truth", "sweep", both, 3)
    assert sorted(estimators) == ["left", "right"] and uses_dirt
    assert all(isinstance(e, ArmDirt) for e in estimators.values())
    networks, _ = make_estimator("cnn", "sweep", both, 3)
    views = {side: networks[side].network.view for side in networks}  # EpisodeTask(ViewedNetwork)
    assert views["left"].other_half is not None and not np.array_equal(views["left"].map_y, views["right"].map_y)
    with pytest.raises(ValueError, match=r"view = 'camera': where both arms work each reads its arm's view"):
        make_estimator("cnn", "sweep", both, 3, view="camera")


def test_each_arm_is_handed_its_half_of_the_dirt_in_its_own_frame():
    seen = {}

    def remember(side):
        return lambda rgb, dirt: seen.setdefault(side, dirt) and ("wipe", FRAMES)

    stroke = np.array([[-0.22, -0.10], [-0.22, 0.08]])
    spec = DirtSpec("wipe", scribble=Scribble((stroke,), 0.006))
    for side in ("right", "left"):
        ArmDirt(remember(side), side)(None, spec)
    right, left = (seen[s].scribble.strokes[0] for s in ("right", "left"))
    np.testing.assert_allclose(right, [[-0.22, 0.0], [-0.22, 0.08]], atol=1e-12)
    np.testing.assert_allclose(left, [[-0.22, 0.10], [-0.22, 0.0]], atol=1e-12)  # mirrored to the right side


def test_a_lentil_near_the_left_sponge_stays_awake(both):
    station = build_station(both, camera=False, lentils=2)
    context = station.diagram.CreateDefaultContext()
    plant_context = station.plant.GetMyMutableContextFromRoot(context)
    under_left = sponge_face_frame(station, "left").CalcPoseInWorld(plant_context).translation() - [0, 0, 0.01]
    far = [-0.22, 0.0, both.table.xyz[2] + 0.001]
    for body, p in zip(station.lentils, [under_left, far]):
        station.plant.SetFreeBodyPose(plant_context, body, RigidTransform(p))
    rest = LentilRest(station)
    rest.update(plant_context)
    assert rest.locked(plant_context).tolist() == [False, True]


def _run(both, task, placement, seed, passes=1):
    import icub_drake

    return icub_drake.run_episode(task, seed=seed, frames="truth", passes=passes, scenario="both_arms",
                                  dirt=sample_whole_table(np.random.default_rng(seed), task, placement).to_dict())


@pytest.mark.slow
def test_the_left_arm_cleans_a_left_table_as_the_right_arm_cleans_its_mirror_image(both):
    """The left arm alone on a left table, against the right-arm station on the same dirt mirrored: the
    same passes to half a point of ink and a tenth of a millimetre of tracking (the model's arms are
    mirror images to a micrometre)."""
    import icub_drake
    from icub_drake.dirt.whole_table import mirror_spec

    spec = sample_whole_table(np.random.default_rng(8), "wipe", "left")
    left = icub_drake.run_episode("wipe", seed=8, frames="truth", passes=2, scenario="both_arms", dirt=spec.to_dict())
    right = icub_drake.run_episode("wipe", seed=8, frames="truth", passes=2, dirt=mirror_spec(spec).to_dict())
    arms = left.metrics["passes"][0]["arms"]
    assert arms["right"]["skipped"] and not arms["left"]["skipped"]
    assert left.status == right.status == "complete"
    np.testing.assert_allclose(left.cleaned, right.cleaned, atol=0.005)
    assert left.cleaned[-1] > 0.95
    for a, b in zip(left.metrics["passes"], right.metrics["passes"]):
        assert abs(a["tracking_error_rms_m"] - b["tracking_error_rms_m"]) < 1e-4
        assert a["arm_contacts"] == 0


@pytest.mark.slow
def test_both_sides_are_cleaned_at_once_and_the_arms_never_touch(both):
    result = _run(both, "sweep", "both", 5, passes=2)
    first = result.metrics["passes"][0]
    assert not first["arms"]["right"]["skipped"] and not first["arms"]["left"]["skipped"]
    assert first["arms"]["left"]["started_s"] == first["arms"]["right"]["started_s"]  # at once: apart
    assert all(p["arm_contacts"] == 0 for p in result.metrics["passes"])
    assert result.status == "complete" and result.cleaned[-1] >= 0.9


@pytest.mark.slow
def test_a_stroke_across_the_middle_is_cleaned_by_both_arms_the_left_delayed_as_long_as_they_would_meet(both):
    stroke = np.array([[-0.23, -0.07], [-0.225, 0.0], [-0.23, 0.07]])
    import icub_drake

    result = icub_drake.run_episode("wipe", seed=1, frames="truth", passes=2, scenario="both_arms",
                                    dirt={"task": "wipe", "scribble": {"strokes": [stroke.tolist()], "width": 0.006}})
    arms = result.metrics["passes"][0]["arms"]
    assert not arms["right"]["skipped"] and not arms["left"]["skipped"]
    # The left waited for the right to clear the middle, not for it to be home again.
    assert arms["right"]["started_s"] + 1.0 < arms["left"]["started_s"] < arms["right"]["home_s"] - 2.0
    assert all(p["arm_contacts"] == 0 for p in result.metrics["passes"])
    assert result.status == "complete" and result.cleaned[-1] >= 0.99


@pytest.mark.slow
def test_simulate_runs_a_whole_table_episode_from_the_command_line(tmp_path, capsys):
    import json

    from icub_drake.cli import main

    out = tmp_path / "run"
    assert main(["simulate", "--task", "wipe", "--scenario", "both_arms", "--seed", "4", "--passes", "1",
                 "--frames", "truth", "--no-video", "--no-replay", "--no-progress", "--out", str(out)]) == 0
    line = capsys.readouterr().out
    assert "arms cleaning: right, left; arm contacts 0" in line
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["scenario"] == "both_arms" and set(metrics["passes"][0]["arms"]) == {"right", "left"}
    spec = json.loads((out / "dirt.json").read_text())
    ys = [p[1] for stroke in spec["scribble"]["strokes"] for p in stroke]
    assert min(ys) < 0 < max(ys)  # seed 4 draws dirt on both sides of the whole table


def test_what_serves_the_right_arm_only_says_so(both):
    from icub_drake.config import ScenarioError
    from icub_drake.robot.press_motion import motion_diagram

    with pytest.raises(ScenarioError, match=r"motion_diagram serves the right arm only; scenario 'both_arms' works arms"):
        motion_diagram(build_station(both), None)  # refused before it reads the motion
    import icub_drake

    with pytest.raises(ValueError, match=r"frames is one callable; scenario 'both_arms' works arms \['right', 'left'\]"):
        icub_drake.run_episode("wipe", frames=lambda rgb: ("wipe", FRAMES), scenario="both_arms", video=False, replay=False)


def test_a_both_arm_campaigns_summary_splits_by_where_the_dirt_lay():
    from icub_drake.campaign.summary import summarise, summary_markdown

    def row(seed, placement, cleaned, contacts=0):
        return {"task": "wipe", "condition": "cnn", "seed": seed, "status": "complete", "error": "", "pass1": cleaned,
                "pass2": cleaned, "pass3": cleaned, "off_table": 0.0, "max_force_N": 7.0, "mean_force_N": 5.0,
                "tracking_rms_mm": 3.0, "arm_table_contacts": 0, "task_correct": True, "realtime_factor": 1.0,
                "placement": placement, "arm_contacts": contacts}

    rows = [row(1, "left", 0.99), row(2, "middle", 0.80), row(3, "middle", 0.99, 2), row(4, "both", 0.97)]
    (s,) = summarise(rows, 3)
    assert list(s["by_placement"]) == ["left", "middle", "both"]
    assert s["by_placement"]["middle"]["n"] == 2 and s["by_placement"]["middle"]["successes"] == 1
    assert s["arm_contacts"] == 2 and s["by_placement"]["middle"]["arm_contacts"] == 2
    text = summary_markdown([s], 3, "cmd")
    assert "| wipe | cnn | middle | 2 | 1 (" in text and "By where the dirt lay" in text
    (single,) = summarise([{**r, "placement": ""} for r in rows], 3)
    assert "by_placement" not in single  # a single-arm campaign's summary is as it was


def test_both_arms_share_one_network():
    estimators, _ = make_estimator("cnn", "wipe", load_scenario("both_arms"), 0)
    right, left = (estimators[side].network.network for side in ("right", "left"))  # EpisodeTask(ViewedNetwork)
    assert right is left

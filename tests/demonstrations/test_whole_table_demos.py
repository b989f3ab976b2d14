"""Whole-table demonstrations (`icub-drake demos --scenario both_arms`): one arm's half of a whole table per
demo, in that arm's frame, its image the arm's view; determinism, resume, randomised scenes."""

import json
import shutil

import numpy as np
import pytest

from icub_drake.cli import main
from icub_drake.config import load_scenario
from icub_drake.demonstrations.dataset import load_dataset
from icub_drake.dirt.spec import dirt_from_dict, load_dirt_spec
from icub_drake.dirt.whole_table import WHOLE_TABLE, split, to_root
from icub_drake.perception.canonical_view import CanonicalView, canonical_images
from icub_drake.perception.data import load_demonstrations

# Seed 15's four demos: a sweep on the left of a middle table, a partly swept right-side table, a wipe of
# the right half of a both-sides table and a partly wiped left half of a middle scribble whose right half
# keeps its ink (the image holds both pens).
SEED = "15"


def _demos(out, *extra):
    return main(["demos", "--count", "4", "--seed", SEED, "--out", str(out), "--workers", "1", "--no-progress",
                 "--scenario", "both_arms", *extra])


@pytest.fixture(scope="module")
def whole(tmp_path_factory):
    out = tmp_path_factory.mktemp("wt") / "a"
    assert _demos(out) == 0
    return out


@pytest.fixture(scope="module")
def both():
    return load_scenario("both_arms")


def _seen(record):
    """The parts of the table the eye saw for `record`: the drawn whole table, or (a partly cleaned half)
    the other half as drawn beside this half as dirt.json holds it, carried back to the root frame."""
    table = dirt_from_dict(record["whole_table"], WHOLE_TABLE)
    if not record["partly_cleaned"]:
        return [table]
    other = "right" if record["arm"] == "left" else "left"
    return [split(table)[other], to_root(load_dirt_spec(record["folder"] / "dirt.json", WHOLE_TABLE), record["arm"])]


def test_each_demo_is_one_arms_half_in_that_arms_frame(whole):
    records = load_dataset(whole)
    manifest = json.loads((whole / "manifest.json").read_text())
    assert manifest["view"] == "arm" and manifest["arms"] == {"right": 2, "left": 2}
    assert "--scenario both_arms" in json.loads((whole / "provenance.json").read_text())["command"]
    assert sorted((r["task"], r["arm"]) for r in records) == [("sweep", "left"), ("sweep", "right"),
                                                              ("wipe", "left"), ("wipe", "right")]
    for r, entry in zip(records, manifest["demos"]):
        assert entry["arm"] == r["arm"] and entry["placement"] == r["placement"] == r["whole_table"]["meta"]["placement"]
        assert r["placement"] in (r["arm"], "middle", "both")
        table = dirt_from_dict(r["whole_table"], WHOLE_TABLE)  # root frame: the left arm's half at y < 0
        labels = json.loads((r["folder"] / "dirt.json").read_text())
        points = np.concatenate(labels["scribble"]["strokes"]) if r["task"] == "wipe" else np.array(labels["lentils"])
        assert (points[:, 1] >= 0).all()  # every arm's half as the right arm sees its own
        own = split(table)[r["arm"]].points()
        sign = -1.0 if r["arm"] == "left" else 1.0
        assert (sign * own[:, 1] >= 0).all()
        if not r["partly_cleaned"]:
            np.testing.assert_allclose(points, own * [1.0, sign], atol=1e-6)  # the left's: the mirror of the root's
        frames = np.array(r["frames"])
        assert np.all(frames[:, 1] > -0.06)  # the teacher demonstrates it in the arm's frame, on the right side
    middle = [r for r in records if r["placement"] == "middle" and r["task"] == "wipe"]
    assert middle, "seed 15 has a middle scribble"
    for r in middle:  # a stump: its half ends on the middle line (the crossing point)
        strokes = json.loads((r["folder"] / "dirt.json").read_text())["scribble"]["strokes"]
        assert min(abs(s[k][1]) for s in strokes for k in (0, -1)) < 1e-6


def test_the_image_is_the_arm_view_of_the_whole_table_as_the_estimator_reads_it(whole, both):
    from icub_drake.estimators import make_estimator
    from icub_drake.eye_view import EyeView

    eye = EyeView(both)
    estimators, _ = make_estimator("cnn", "wipe", both, 0)
    images = load_demonstrations(whole).images
    pens = 0
    for r, stored in zip(load_dataset(whole), images):
        parts = _seen(r)
        raw = eye.render(parts[0]) if len(parts) == 1 else eye.render_parts(parts)
        assert np.array_equal(stored, CanonicalView.of(both, side=r["arm"])(raw)), r["id"]
        # What the arm's estimator in an episode hands its network: the same image.
        assert np.array_equal(stored, estimators[r["arm"]].network.view(raw)), r["id"]
        pens += len(parts) == 2 and all(p is not None and p.scribble is not None for p in parts)
    assert pens >= 1  # a partly wiped half beside the other half's fresh ink
    # Nothing carries the images again: they are already in the view the network reads.
    assert canonical_images(whole, images) is images


def test_two_workers_reproduce_the_manifest_and_a_resume_completes_it(whole, tmp_path):
    b = tmp_path / "b"
    assert main(["demos", "--count", "4", "--seed", SEED, "--out", str(b), "--workers", "2", "--no-progress",
                 "--scenario", "both_arms"]) == 0
    assert (b / "manifest.json").read_bytes() == (whole / "manifest.json").read_bytes()
    d = tmp_path / "d"
    shutil.copytree(whole, d)
    (d / "demos" / "000003" / "demo.json").unlink()  # interrupted before the last file of demo 3
    assert _demos(d) == 0
    resumed = json.loads((d / "provenance.json").read_text())
    assert resumed["made"] == 1 and resumed["skipped"] == 3
    assert (d / "manifest.json").read_bytes() == (whole / "manifest.json").read_bytes()
    for name in ("image.png", "dirt.json", "trajectory.npz", "demo.json"):
        assert (d / "demos" / "000003" / name).read_bytes() == (whole / "demos" / "000003" / name).read_bytes()


def test_randomised_whole_table_demos_keep_the_plain_ones_dirt_and_are_seen_through_their_scenes_arm_view(whole, both, tmp_path):
    from icub_drake.appearance import randomize
    from icub_drake.eye_view import EyeView

    r = tmp_path / "r"
    assert _demos(r, "--randomize", "random") == 0
    images = load_demonstrations(r).images
    assert canonical_images(r, images) is images  # its scenes' head poses are carried by the arm view already
    checked = 0
    for a, b, stored in zip(load_dataset(whole), load_dataset(r), images):
        assert a["whole_table"] == b["whole_table"] and a["frames"] == b["frames"] and a["arm"] == b["arm"]
        assert (a["folder"] / "dirt.json").read_bytes() == (b["folder"] / "dirt.json").read_bytes()
        if b["arm"] != "left" or checked:
            continue
        # The scene as the data set drew it (its stream of its own), rendered and carried to the left arm's view.
        rng = np.random.default_rng(np.random.SeedSequence(int(SEED), spawn_key=(b["index"], 1)))
        scene = randomize(both, rng, b["scene"]["families"])
        assert scene.fixed_joints_deg["neck_yaw"] == b["scene"]["neck_yaw_deg"] != both.fixed_joints_deg["neck_yaw"]
        parts = _seen(b)
        pool = sum(len(p.lentils) for p in parts if p is not None and p.lentils is not None)
        eye = EyeView(scene, lentil_pool=pool)
        raw = eye.render(parts[0]) if len(parts) == 1 else eye.render_parts(parts)
        assert np.array_equal(stored, CanonicalView.of(scene, side="left")(raw)), b["id"]
        checked += 1
    assert checked == 1

"""The dataset: determinism (1 vs 2 workers, byte-identical manifest), resume, loader errors, CLI."""

import json
import shutil

import numpy as np
import pytest

from icub_drake.cli import main
from icub_drake.demonstrations.dataset import dataset_plan, load_dataset, load_trajectory


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    out = tmp_path_factory.mktemp("ds") / "a"
    assert main(["demos", "--count", "4", "--seed", "7", "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    return out


def test_splits_and_balance():
    plan = dataset_plan(1000, 0)
    tasks = [e["task"] for e in plan]
    assert tasks.count("wipe") == 500
    assert sum(e["split"] == "train" for e in plan) == 700
    assert sum(e["fig4"] == "fit" for e in plan) == 500 and sum(e["fig4"] == "val" for e in plan) == 200
    assert all(e["fig4"] is None for e in plan if e["split"] == "test")
    with pytest.raises(ValueError, match="expected an even number"):
        dataset_plan(5, 0)


def test_tiny_dataset_loads_with_valid_shapes(tiny):
    records = load_dataset(tiny)
    assert [r["index"] for r in records] == [0, 1, 2, 3]
    assert sorted(r["task"] for r in records) == ["sweep", "sweep", "wipe", "wipe"]
    for r in records:
        arrays = load_trajectory(r)
        assert arrays["X_hand"].shape[1] == 7 and arrays["q"].shape[1] == 7
        assert np.asarray(r["trajectory"]).shape == (200, 4)
        assert (r["folder"] / "image.png").exists() and (r["folder"] / "dirt.json").exists()
    provenance = json.loads((tiny / "provenance.json").read_text())
    assert provenance["made"] == 4 and "created" in provenance
    assert "created" not in (tiny / "manifest.json").read_text()


def test_two_workers_reproduce_the_manifest_and_another_seed_differs(tiny, tmp_path):
    b = tmp_path / "b"
    assert main(["demos", "--count", "4", "--seed", "7", "--out", str(b), "--workers", "2", "--no-progress"]) == 0
    assert (b / "manifest.json").read_bytes() == (tiny / "manifest.json").read_bytes()
    c = tmp_path / "c"
    assert main(["demos", "--count", "4", "--seed", "8", "--out", str(c), "--workers", "1", "--no-progress"]) == 0
    assert (c / "manifest.json").read_bytes() != (tiny / "manifest.json").read_bytes()


def test_resume_after_interruption_and_corruption_is_named(tiny, tmp_path):
    d = tmp_path / "d"
    shutil.copytree(tiny, d)
    (d / "demos" / "000002" / "demo.json").unlink()  # interrupted before the last file of demo 2
    with pytest.raises(ValueError, match="demo 000002: demo.json missing"):
        load_dataset(d)
    first = json.loads((tiny / "provenance.json").read_text())
    assert main(["demos", "--count", "4", "--seed", "7", "--out", str(d), "--workers", "1", "--no-progress"]) == 0
    resumed = json.loads((d / "provenance.json").read_text())
    assert resumed["made"] == 1 and resumed["skipped"] == 3
    # The resumed run's time adds to the first run's: the figure stays the data set's whole generation time.
    assert resumed["runs"] == 2 and resumed["wall_time_s"] > first["wall_time_s"]
    assert (d / "manifest.json").read_bytes() == (tiny / "manifest.json").read_bytes()
    # Corrupt demo 1's trajectory: the loader names the record and the problem.
    (d / "demos" / "000001" / "trajectory.npz").write_bytes(b"garbage")
    with pytest.raises(ValueError, match="demo 000001: trajectory.npz does not match its recorded sha256"):
        load_dataset(d)
    with pytest.raises(ValueError, match="holds a dataset with seed 7"):
        main_raising(["demos", "--count", "4", "--seed", "9", "--out", str(d), "--workers", "1", "--no-progress"])


def main_raising(argv):
    from icub_drake.cli import build_parser

    args = build_parser().parse_args(argv)
    return args._run(args)


def test_overlay_and_fig4_export_cli(tiny, tmp_path, capsys):
    png = tmp_path / "overlay.png"
    assert main(["overlay", "--dataset", str(tiny), "--index", "1", "--out", str(png)]) == 0
    import cv2

    img = cv2.imread(str(png))
    assert img.shape == (480, 640, 3)
    # The red initial-frame circle is drawn (pure red pixels exist only in the overlay).
    assert np.any((img[:, :, 2] > 230) & (img[:, :, 1] < 30) & (img[:, :, 0] < 30))
    assert main(["overlay", "--dataset", str(tiny), "--index", "9", "--out", str(png)]) == 2
    assert "demo index 9 not found" in capsys.readouterr().err
    # 4 demos leave no validation demos: the exporter says so.
    assert main(["demos", "--out", str(tiny), "--fig4", str(tmp_path / "fig4.npz"), "--task", "both"]) == 2
    assert "no both demonstrations in the 'val' split" in capsys.readouterr().err


def test_fig4_split_format(tiny):
    from icub_drake.demonstrations.export import fig4_split

    records = load_dataset(tiny)
    for r in records:
        r["fig4"] = "fit" if r["index"] < 2 else "val"
    split = fig4_split(records, -0.03, task="both")
    assert split["X_train"].shape == (2, 200, 4) and split["A_val"].shape == (2, 4, 4, 4)
    assert np.allclose(split["X_train"][0, :, 0], np.arange(1, 201) * 0.01)
    assert np.allclose(split["b_train"][:, 1, 1:3], [r["frames"][0][:2] for r in records[:2]])


def test_demos_stats_tabulates_the_data_set(tiny, capsys):
    assert main(["demos-stats", "--dataset", str(tiny)]) == 0
    out = capsys.readouterr().out
    assert "| demonstrations | 2 | 2 | 4 |" in out and "| initial |" in out
    assert main(["demos-stats", "--dataset", str(tiny / "nowhere")]) == 2


def test_randomised_demos_keep_the_plain_ones_dirt_and_trajectory_and_record_their_scene(tiny, tmp_path, capsys):
    r = tmp_path / "r"
    assert main(["demos", "--count", "4", "--seed", "7", "--out", str(r), "--workers", "1", "--no-progress",
                 "--randomize", "random"]) == 0
    plain, randomised = load_dataset(tiny), load_dataset(r)
    for a, b in zip(plain, randomised):
        assert a["trajectory"] == b["trajectory"] and a["frames"] == b["frames"]
        assert (a["folder"] / "dirt.json").read_bytes() == (b["folder"] / "dirt.json").read_bytes()
        assert b["scene"]["families"] == ["texture", "light", "distractors", "pose"] and "scene" not in a
        assert (a["folder"] / "image.png").read_bytes() != (b["folder"] / "image.png").read_bytes()
    assert json.loads((r / "manifest.json").read_text())["randomize"] == ["texture", "light", "distractors", "pose"]
    assert "--randomize texture,light,distractors,pose" in json.loads((r / "provenance.json").read_text())["command"]
    # Resuming with other families is refused, naming both.
    assert main(["demos", "--count", "4", "--seed", "7", "--out", str(r), "--no-progress", "--randomize", "light"]) == 2
    assert "randomize ['texture', 'light', 'distractors', 'pose']; expected" in capsys.readouterr().err
    assert main(["demos", "--count", "4", "--seed", "7", "--out", str(tmp_path / "x"), "--randomize", "heights"]) == 2
    assert "--randomize 'heights': expected families among" in capsys.readouterr().err


@pytest.mark.parametrize("families", ["height", "higher"])
def test_a_demonstration_on_a_table_of_another_height_is_made_on_that_table(tiny, tmp_path, families):
    from icub_drake.config import torso_pitch_for_table

    r = tmp_path / "h"
    assert main(["demos", "--count", "4", "--seed", "7", "--out", str(r), "--workers", "1", "--no-progress",
                 "--randomize", families]) == 0
    paired, heights = 0, []
    for a, b in zip(load_dataset(tiny), load_dataset(r)):
        z = b["scene"]["table_z_m"]
        heights.append(z)
        assert b["scene"]["torso_pitch_deg"] == pytest.approx(torso_pitch_for_table(z))  # leaned back on a higher one
        if a["attempts"] == b["attempts"] == 1:  # else a failed attempt drew other dirt in one of them
            assert z != -0.03 and a["teacher"] == b["teacher"]  # the same plan, made on the table where it stands
            assert np.allclose(np.array(a["frames"])[:, :2], np.array(b["frames"])[:, :2], atol=2e-3)  # contact starts a little earlier or later
            paired += 1
        on_table = np.array(b["trajectory"])[:, 3]
        assert abs(np.median(on_table) - z) < 0.003, (np.median(on_table), z)  # the sponge on that top
    assert paired >= 2
    assert (max(heights) > -0.03) == (families == "higher")


def test_evaluate_estimator_reads_a_data_set_of_other_head_poses_through_the_canonical_view(tiny, tmp_path):
    from icub_drake.config import DEFAULT_CHECKPOINT, load_scenario
    from icub_drake.appearance import recorded_scene
    from icub_drake.perception.canonical_view import CanonicalView, canonical_images
    from icub_drake.perception.data import load_demonstrations

    r = tmp_path / "p"  # 8 demonstrations: the trajectory AME's TP-GMMs need two of each task in "fit"
    assert main(["demos", "--count", "8", "--seed", "7", "--out", str(r), "--workers", "1", "--no-progress",
                 "--randomize", "pose,height"]) == 0
    images = load_demonstrations(r).images
    canonical = canonical_images(r, images)
    base = load_scenario()
    for record, image, seen in zip(load_dataset(r), images, canonical):
        assert np.array_equal(seen, CanonicalView.of(recorded_scene(base, record["scene"]))(image))
        assert not np.array_equal(seen, image)
    plain = load_demonstrations(tiny).images
    assert canonical_images(tiny, plain) is plain  # one view only: nothing to carry
    results = {}
    for view in ("canonical", "camera"):
        assert main(["evaluate-estimator", "--dataset", str(r), "--split", "train", "--ckpt", str(DEFAULT_CHECKPOINT),
                     "--view", view, "--threads", "1", "--out", str(tmp_path / view)]) == 0
        results[view] = json.loads((tmp_path / view / "results.json").read_text())
        assert results[view]["view"] == view
    assert results["canonical"]["position_ame_m"] != results["camera"]["position_ame_m"]

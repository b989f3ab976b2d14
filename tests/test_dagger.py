"""One DAgger step from the command line: a network's closed-loop looks recorded with the teacher's plans
(`dagger-looks`), then added to a data set's fit split (`dagger-set`)."""

import json
import shutil

import numpy as np
import pytest

from icub_drake.cli import main
from icub_drake.simulate import DEFAULT_CHECKPOINT

pytestmark = pytest.mark.skipif(not DEFAULT_CHECKPOINT.is_file(), reason="the shipped estimator is not here")


@pytest.fixture(scope="module")
def looks(tmp_path_factory):
    out = tmp_path_factory.mktemp("looks")
    assert main(["dagger-looks", "--task", "wipe", "--seeds", "3", "--timing", "short", "--redraws", "2",
                 "--workers", "1", "--appearance", "light", "--out", str(out)]) == 0
    return out


def test_a_bad_appearance_is_refused_before_any_episode(tmp_path, capsys):
    assert main(["dagger-looks", "--task", "wipe", "--seeds", "3", "--appearance", "marble", "--out", str(tmp_path)]) == 2
    assert "--appearance 'marble'" in capsys.readouterr().err


def test_a_lentil_layout_is_refused_for_wipes_before_any_episode(tmp_path, capsys):
    assert main(["dagger-looks", "--task", "wipe", "--seeds", "3", "--layout", "groups", "--out", str(tmp_path)]) == 2
    assert "--layout groups with --task wipe" in capsys.readouterr().err


def test_a_named_layout_draws_every_table_of_it(monkeypatch):
    import icub_drake.simulate as simulate
    from icub_drake.dagger import record_looks

    seen = []

    def stop(scene, spec, *args, **kwargs):
        seen.append(spec.meta["layout"])
        raise RuntimeError("stop")

    monkeypatch.setattr(simulate, "simulate_episode", stop)
    for seed in (0, 1, 2):
        with pytest.raises(RuntimeError, match="stop"):
            record_looks(seed, "sweep", DEFAULT_CHECKPOINT, None, layout="groups")
    assert seen == ["groups"] * 3


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    out = tmp_path_factory.mktemp("ds") / "tiny"
    assert main(["demos", "--count", "4", "--seed", "7", "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    return out


def test_each_look_is_recorded_with_the_networks_reading_and_the_teachers_plans(looks):
    records = sorted((json.loads(p.read_text()) for p in looks.glob("seed3_look*.json")), key=lambda r: r["look"])
    assert [r["look"] for r in records] == list(range(1, len(records) + 1)) and len(records) >= 2
    for r in records:
        assert r["task"] == "wipe" and r["cnn_task"] in ("wipe", "sweep")
        assert np.array(r["cnn_frames"]).shape == (3, 3)
        assert all(np.array(f).shape == (3, 3) for f in r["teacher_frames"]) and len(r["teacher_frames"]) <= 2
        assert (looks / f"seed3_look{r['look']}_raw.png").is_file() and (looks / f"seed3_look{r['look']}.png").is_file()
    assert records[0]["teacher_frames"], "the first look of a fresh table has a teacher plan"


def test_the_later_looks_enter_the_fit_split_repeat_times_and_a_held_out_seed_stays_out(looks, dataset, tmp_path, capsys):
    from icub_drake.perception.data import load_npz

    later = len(list(looks.glob("seed3_look*.json"))) - 1
    out = tmp_path / "set.npz"
    assert main(["dagger-set", "--dataset", str(dataset), "--looks", str(looks), "--repeat", "2", "--out", str(out)]) == 0
    data = load_npz(out)
    assert len(data) == 4 + later and data.images.shape[1:] == (240, 320, 3)
    added = np.arange(4, 4 + later)
    fit = data.splits["fit"]
    assert all((fit == i).sum() == 2 for i in added) and not np.isin(added, data.splits["test"]).any()
    assert (data.tasks[added] == 0).all()  # wipe, the episode's task, whatever the network read
    assert main(["dagger-set", "--dataset", str(dataset), "--looks", str(looks), "--hold-out", "3",
                 "--out", str(tmp_path / "none.npz")]) == 2
    assert "no labelled later looks" in capsys.readouterr().err and not (tmp_path / "none.npz").exists()
    assert main(["dagger-set", "--dataset", str(dataset), "--out", str(tmp_path / "x.npz")]) == 2


def test_two_data_sets_are_joined_split_by_split(looks, dataset, tmp_path):
    from icub_drake.perception.data import load_demonstrations, load_npz

    one = load_demonstrations(dataset)
    copy = tmp_path / "copy"
    shutil.copytree(dataset, copy)
    out = tmp_path / "two.npz"
    assert main(["dagger-set", "--dataset", str(dataset), "--dataset", str(copy), "--looks", str(looks),
                 "--repeat", "1", "--out", str(out)]) == 0
    data = load_npz(out)
    assert len(data) == 8 + len(list(looks.glob("seed3_look*.json"))) - 1
    for name in set(one.splits) - {"fit"}:  # the second set's entries follow the first's
        assert data.splits[name].tolist() == one.splits[name].tolist() + (one.splits[name] + 4).tolist()
    fit = one.splits["fit"].tolist()
    assert data.splits["fit"][:2 * len(fit)].tolist() == fit + [i + 4 for i in fit]
    assert np.array_equal(data.images[4:8], data.images[:4]) and np.array_equal(data.tasks[4:8], one.tasks)


def test_a_folder_given_twice_is_refused(looks, dataset, tmp_path, capsys):
    for twice in (["--dataset", str(dataset), "--dataset", str(dataset) + "/", "--looks", str(looks)],
                  ["--dataset", str(dataset), "--looks", str(looks), "--looks", str(looks)]):
        assert main(["dagger-set", *twice, "--out", str(tmp_path / "x.npz")]) == 2
        assert "given twice" in capsys.readouterr().err and not (tmp_path / "x.npz").exists()

"""Smoke tests of `icub-drake train` and `icub-drake evaluate-estimator` on a tiny dev npz."""

import json

import numpy as np
import pytest

from icub_drake.cli import main


@pytest.fixture(scope="module")
def tiny_npz(tiny_data, tmp_path_factory):
    path = tmp_path_factory.mktemp("data") / "tiny.npz"
    np.savez(path, images=tiny_data.images, tasks=tiny_data.tasks, frames=tiny_data.frames,
             trajectories=tiny_data.trajectories, **{f"split_{k}": v for k, v in tiny_data.splits.items()})
    return path


def test_train_then_evaluate(tiny_npz, tmp_path, capsys):
    ckpt = tmp_path / "m.safetensors"
    assert main(["train", "--dataset", str(tiny_npz), "--out", str(ckpt), "--epochs", "1", "--threads", "1",
                 "--no-progress"]) == 0
    assert "val position AME" in capsys.readouterr().out
    config = json.loads((tmp_path / "m.config.json").read_text())
    assert config["arch"] == "default" and config["seed"] == 0 and config["device"] == "cpu"
    assert main(["evaluate-estimator", "--dataset", str(tiny_npz), "--ckpt", str(ckpt), "--threads", "1"]) == 0
    out = tmp_path / "m.eval-test"
    results = json.loads((out / "results.json").read_text())
    assert len(results["position_ame_m"]) == 4 and 0 <= results["task_accuracy"] <= 1
    assert "trajectory_ame_m" in results and results["training"]["epochs"] == 1
    assert "| | initial | intermediate | final | mean |" in (out / "table.md").read_text()
    assert (out / "fig6.png").read_bytes()[:4] == b"\x89PNG" and (out / "tpgmm.npz").exists()


def test_train_on_two_data_sets_fits_on_both_fit_splits(tiny_npz, tmp_path):
    ckpt = tmp_path / "m.safetensors"
    assert main(["train", "--dataset", str(tiny_npz), "--dataset", str(tiny_npz), "--out", str(ckpt), "--epochs", "1",
                 "--threads", "1", "--no-progress"]) == 0
    config = json.loads((tmp_path / "m.config.json").read_text())
    assert config["dataset"] == [str(tiny_npz)] * 2
    assert config["command"].count("--dataset") == 2
    from icub_drake.perception import load_estimator

    n_fit = len(np.load(tiny_npz)["split_fit"])
    assert load_estimator(ckpt).metadata["training"]["n_train"] == 2 * n_fit


def test_train_init_fine_tunes_a_checkpoint_and_refuses_another_architecture(tiny_npz, tiny_ckpt, tmp_path, capsys):
    from icub_drake.io import sha256_file
    from icub_drake.perception import load_estimator

    ckpt = tmp_path / "f.safetensors"
    assert main(["train", "--dataset", str(tiny_npz), "--out", str(ckpt), "--epochs", "1", "--threads", "1",
                 "--no-progress", "--init", str(tiny_ckpt)]) == 0
    assert load_estimator(ckpt).metadata["training"]["init_sha256"] == sha256_file(tiny_ckpt)
    assert json.loads((tmp_path / "f.config.json").read_text())["init"] == str(tiny_ckpt)
    capsys.readouterr()
    assert main(["train", "--dataset", str(tmp_path / "nothing"), "--arch", "paper", "--out", str(tmp_path / "p.safetensors"),
                 "--init", str(tiny_ckpt)]) == 2  # refused before the data set is read
    err = capsys.readouterr().err.strip()
    assert f"--init {tiny_ckpt} holds a 'default' network but --arch is 'paper'" in err and len(err.splitlines()) == 1


def test_bad_arguments_are_one_line_errors(tiny_npz, tmp_path, capsys):
    assert main(["train", "--dataset", str(tiny_npz), "--out", str(tmp_path / "m.pt")]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and "expected a path ending in .safetensors" in err
    assert main(["evaluate-estimator", "--dataset", str(tiny_npz), "--ckpt", str(tmp_path / "none.safetensors")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["train", "--dataset", str(tmp_path / "nothing"), "--out", str(tmp_path / "m.safetensors")]) == 2


@pytest.mark.slow
@pytest.mark.parametrize("signame", ["SIGTERM", "SIGINT"])
def test_sigterm_or_ctrl_c_stops_train_after_a_whole_epoch_and_a_rerun_resumes_it(tiny_npz, tmp_path, signame):
    import csv
    import os
    import signal
    import subprocess
    import sys
    import time

    ckpt = tmp_path / "m.safetensors"
    argv = [sys.executable, "-m", "icub_drake", "train", "--dataset", str(tiny_npz), "--out", str(ckpt), "--epochs",
            "40", "--threads", "1", "--no-progress"]
    env = os.environ | {"PYTHONWARNINGS": "ignore"}
    curve = tmp_path / "m.curve.csv"
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and proc.poll() is None and not (curve.exists() and curve.stat().st_size):
        time.sleep(0.05)
    proc.send_signal(getattr(signal, signame))
    assert proc.wait(timeout=120) == 130
    assert not ckpt.exists() and (tmp_path / "m.resume.pt").exists()
    before = list(csv.DictReader(curve.open()))
    assert 1 <= len(before) < 40
    done = subprocess.run(argv, capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    after = list(csv.DictReader(curve.open()))
    assert len(after) == 40 and ckpt.exists()
    keys = [k for k in before[0] if k != "epoch_seconds"]
    assert [{k: r[k] for k in keys} for r in after[:len(before)]] == [{k: r[k] for k in keys} for r in before]

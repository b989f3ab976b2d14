"""Smoke test of `icub-drake tpgmm-study` with tiny parameters, and its pieces."""

import argparse
import csv
import importlib
import json

import numpy as np
import pytest

from icub_drake.learning import fig4_study
from icub_drake.learning.synthetic import make_wipe_demos

TINY = ["--synthetic", "--n-train", "12", "--n-val", "4", "--n-steps", "40", "--counts", "3,6,12",
        "--draws", "2", "--n-components", "3", "--seed", "3", "--no-progress"]


def _run_direct(argv):
    parser = argparse.ArgumentParser()
    fig4_study.add_arguments(parser)
    return fig4_study.run(parser.parse_args(argv))


def _check_outputs(out):
    lines = (out / "fig4_study.csv").read_text().splitlines()
    header = json.loads(lines[0][2:])
    assert header["source"].startswith("synthetic (n_train=12, n_val=4, n_steps=40, seed=3)")
    rows = list(csv.DictReader(lines[1:]))
    assert [int(r["n_demos"]) for r in rows] == [3, 6, 12]
    mean = np.array([float(r["mean_error_m"]) for r in rows])
    assert np.all((mean > 0.001) & (mean < 0.2))  # metres: a wipe is 15-30 cm long
    result = json.loads((out / "fig4_study.json").read_text())
    assert np.array(result["errors_m"]).shape == (3, 2)
    np.testing.assert_allclose(np.mean(result["errors_m"], axis=1), mean, atol=1e-6)
    assert result["chosen_n_demos"] in (3, 6, 12)
    assert (out / "fig4_study.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(out.glob(".*.tmp"))
    return result


def test_study_runs_and_writes_csv_json_png(tmp_path, capsys):
    assert _run_direct(TINY + ["--out", str(tmp_path)]) == 0
    result = _check_outputs(tmp_path)
    assert f"chosen number of demonstrations: {result['chosen_n_demos']}" in capsys.readouterr().out
    # Same seed, same numbers.
    again = tmp_path / "again"
    _run_direct(TINY + ["--out", str(again)])
    assert json.loads((again / "fig4_study.json").read_text())["errors_m"] == result["errors_m"]


def test_cli_main_registers_the_study(tmp_path):
    cli = importlib.import_module("icub_drake.cli")
    assert cli.main(["tpgmm-study", *TINY, "--out", str(tmp_path)]) == 0
    _check_outputs(tmp_path)


def test_dataset_npz_split_and_errors(tmp_path):
    X, A, b = make_wipe_demos(10, n_steps=30, random_state=0)
    path = tmp_path / "split.npz"
    np.savez(path, X_train=X[:7], A_train=A[:7], b_train=b[:7], X_val=X[7:], A_val=A[7:], b_val=b[7:])
    out = tmp_path / "out"
    assert _run_direct(["--dataset", str(path), "--counts", "3,7", "--draws", "2", "--n-components", "3",
                        "--no-progress", "--out", str(out)]) == 0
    assert json.loads((out / "fig4_study.json").read_text())["n_train"] == 7
    with pytest.raises(ValueError, match=r"is a folder; export its Fig. 4 split first \(icub-drake demos"):
        _run_direct(["--dataset", str(tmp_path), "--out", str(out)])
    np.savez(path, X_train=X)
    with pytest.raises(ValueError, match=r"lacks arrays \['A_train'"):
        _run_direct(["--dataset", str(path), "--out", str(out)])
    with pytest.raises(ValueError, match=r"--counts must lie in \[1, 12\]"):
        _run_direct(TINY[:-1] + ["--counts", "3,13", "--out", str(out)])


def test_choose_count_takes_smallest_within_tolerance():
    mean = np.array([0.05, 0.03, 0.0205, 0.0200, 0.0201])
    assert fig4_study.choose_count([5, 10, 70, 200, 500], mean, 0.05) == 70
    assert fig4_study.choose_count([5, 10, 70, 200, 500], mean, 0.0) == 200

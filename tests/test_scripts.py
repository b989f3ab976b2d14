"""Every script under benchmarks/, experiments/ and docs/figures/ still starts against the package as it is: its imports
resolve and its options parse (`--help`). What they measure is in their results files."""

import subprocess
import sys
from pathlib import Path

import pytest

from icub_drake.config import REPO_ROOT

SCRIPTS = sorted([*REPO_ROOT.glob("benchmarks/*.py"), *REPO_ROOT.glob("experiments/*/*.py"), *REPO_ROOT.glob("docs/figures/*.py")])


def test_the_scripts_are_found():
    assert len(SCRIPTS) >= 20 and any(p.parts[-3] == "experiments" for p in SCRIPTS)


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: str(p.relative_to(REPO_ROOT)))
def test_script_help_runs(script: Path):
    done = subprocess.run([sys.executable, str(script), "--help"], capture_output=True, text=True, timeout=120,
                          cwd=REPO_ROOT)
    assert done.returncode == 0, done.stderr[-1500:]
    assert "usage:" in done.stdout


def _sweep_layouts():
    import importlib.util

    spec = importlib.util.spec_from_file_location("sweep_layouts", REPO_ROOT / "benchmarks" / "sweep_layouts.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_jittered_layout_moves_each_lentil_a_little_and_keeps_it_in_the_workspace_and_apart():
    import numpy as np

    from icub_drake.dirt.spec import LENTIL_DIAMETER, WORKSPACE, load_dirt_spec

    module = _sweep_layouts()
    lentils = load_dirt_spec(module.LAYOUTS / "corners.json").lentils
    moved = module.jittered(lentils, np.random.default_rng(3), 0.005)
    assert moved.shape == lentils.shape and np.abs(moved - lentils).max() <= 0.005
    assert (np.abs(moved - lentils) > 1e-4).mean() > 0.8 and WORKSPACE.contains(moved).all()
    d = np.linalg.norm(moved[:, None] - moved[None], axis=2) + np.eye(len(moved))
    assert d.min() >= LENTIL_DIAMETER
    assert np.array_equal(moved, module.jittered(lentils, np.random.default_rng(3), 0.005))


def test_sweep_layouts_refuses_an_unknown_layout(capsys):
    with pytest.raises(SystemExit) as stop:
        _sweep_layouts().main(["--layout", "spiral"])
    assert stop.value.code == 2 and "--layout spiral: expected one of corners" in capsys.readouterr().err

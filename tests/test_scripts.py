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


def test_sweep_layouts_refuses_an_unknown_layout(capsys):
    with pytest.raises(SystemExit) as stop:
        _sweep_layouts().main(["--layout", "spiral"])
    assert stop.value.code == 2 and "--layout spiral: expected one of corners" in capsys.readouterr().err

"""The package outside the checkout: a wheel built from it carries its scenarios, URDFs and shipped models,
and runs from another folder (slow: builds a wheel, renders the station, runs a one-pass episode)."""

import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from icub_drake.config import REPO_ROOT

pytestmark = pytest.mark.slow

SHIPPED = ["models/scenarios/default.yaml", "models/urdf/table.urdf", "models/urdf/bin.urdf",
           "models/urdf/sponge_tool.urdf", "models/urdf/lentil.urdf", "models/estimator/default.safetensors",
           "models/estimator/whole_table.safetensors", "models/estimator/tpgmm.npz"]


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """The folder the wheel was installed into (--target: the checkout's package is not on its path)."""
    tmp = tmp_path_factory.mktemp("wheel")
    # From the tracked files alone, as a fresh clone has them: a build/ left in the checkout is not reused.
    source = tmp / "source"
    tracked = subprocess.run(["git", "ls-files", "-z"], cwd=REPO_ROOT, capture_output=True, check=True).stdout
    for name in filter(None, tracked.decode().split("\0")):
        if (REPO_ROOT / name).is_file():
            (source / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(REPO_ROOT / name, source / name)
    # No build isolation: the build backend is the environment's (a dev dependency), nothing is fetched.
    subprocess.run([sys.executable, "-m", "pip", "wheel", str(source), "--no-deps", "--no-build-isolation",
                    "--quiet", "-w", str(tmp / "dist")], check=True, timeout=600)
    (wheel,) = (tmp / "dist").glob("icub_drake-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    assert {f"icub_drake/{f}" for f in SHIPPED} <= names, sorted(n for n in names if "/models/" in n)
    # The licence and its notice on the iCub model, as the checkout has them, and named in the metadata.
    (info,) = {n.split("/")[0] for n in names if n.split("/")[0].endswith(".dist-info")}
    assert zipfile.ZipFile(wheel).read(f"{info}/licenses/LICENSE") == (REPO_ROOT / "LICENSE").read_bytes()
    metadata = zipfile.ZipFile(wheel).read(f"{info}/METADATA").decode()
    assert "License-Expression: BSD-3-Clause" in metadata and "License-File: LICENSE" in metadata
    subprocess.run([sys.executable, "-m", "pip", "install", str(wheel), "--no-deps", "--quiet",
                    "--target", str(tmp / "site")], check=True, timeout=600)
    return tmp / "site"


def run_outside(installed: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(installed)}
    return subprocess.run([sys.executable, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=900)


def test_the_installed_package_finds_its_models_inside_itself(installed, tmp_path):
    probe = ("import icub_drake, icub_drake.config as c; "
             "print(icub_drake.__file__); print(c.DATA_ROOT); print(c.DEFAULT_CHECKPOINT)")
    out = run_outside(installed, tmp_path, "-c", probe)
    assert out.returncode == 0, out.stderr
    package, data_root, checkpoint = out.stdout.split()
    assert Path(package).is_relative_to(installed) and Path(data_root) == installed / "icub_drake"
    assert Path(checkpoint).is_file() and Path(checkpoint).is_relative_to(installed)


def test_the_installed_package_runs_the_demo_and_an_episode_from_another_folder(installed, tmp_path):
    out = run_outside(installed, tmp_path, "-m", "icub_drake", "demo", "--station-only", "--out", "demo")
    assert out.returncode == 0, out.stderr[-2000:]
    assert any((tmp_path / "demo").iterdir())
    out = run_outside(installed, tmp_path, "-m", "icub_drake", "simulate", "--task", "wipe", "--passes", "1",
                      "--seed", "3", "--out", "episode", "--no-progress",
                      "--no-replay")
    assert out.returncode == 0, out.stderr[-2000:]
    metrics = json.loads((tmp_path / "episode" / "metrics.json").read_text())
    assert metrics["status"] == "complete" and len(metrics["passes"]) == 1
    assert metrics["passes"][0]["ink_removed_fraction"] > 0.3

"""Every CLI subcommand, smoke-tested through `icub_drake.cli.main`."""

import json
import shutil

import pytest

from icub_drake.cli import COMMANDS, main


def test_help_lists_every_command(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--help"])
    assert exit_info.value.code == 0
    out = capsys.readouterr().out
    assert all(name in out for name in COMMANDS)


def test_demo_station_writes_a_complete_run_folder(tmp_path, capsys):
    assert main(["demo", "--station-only", "--out", str(tmp_path / "run")]) == 0
    out = tmp_path / "run" / "station"
    for name in ("rgb.png", "depth.png", "scenario.yaml", "run.json"):
        assert (out / name).stat().st_size > 0
    info = json.loads((out / "run.json").read_text())
    assert info["scenario"] == "default" and info["package_version"]
    assert min(info["image_mean_rgb"]) > 100  # mostly white table
    if shutil.which("dot"):
        assert (out / "station.svg").read_text().lstrip().startswith(("<?xml", "<svg"))
    assert not list(out.glob(".*.tmp"))
    assert "wrote" in capsys.readouterr().out


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz 'dot' not installed (make installs it)")
def test_diagram_writes_svg_naming_the_systems(tmp_path):
    out = tmp_path / "station.svg"
    assert main(["diagram", "--out", str(out)]) == 0
    svg = out.read_text()
    for name in ("plant", "scene_graph", "camera", "right_arm"):
        assert name in svg


def test_bad_scenario_is_one_clear_line(tmp_path, capsys):
    assert main(["demo", "--scenario", "nowhere", "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("icub-drake demo: error: scenario 'nowhere' not found")
    assert not (tmp_path / "r").exists()

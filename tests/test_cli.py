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


def test_version_and_python_dash_m_run_the_same_command_line():
    import subprocess
    import sys

    import icub_drake

    done = subprocess.run([sys.executable, "-m", "icub_drake", "--version"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and done.stdout.strip() == f"icub-drake {icub_drake.__version__}"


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


@pytest.mark.parametrize(
    "make_input, option, message",
    [
        (lambda d: d, "--dirt", "dirt spec {} is a directory; expected a JSON file"),
        (lambda d: _write(d / "deep.json", "[" * 100000 + "]" * 100000), "--dirt", "deep.json: nested too deeply"),
        (lambda d: _write(d / "heap.json", json.dumps({"task": "sweep", "lentils": [[-0.2, 0.1]] * 5})), "--dirt",
         "heap.json: lentils[0] and lentils[1] are 0.0 mm apart"),
        (lambda d: _write(d / "s.yaml", "contact:\n  time_step: 10\n"), "--scenario",
         "s.yaml: contact.time_step: 10.0 is out of range"),
        (lambda d: _write(d / "s.yaml", ""), "--scenario", "s.yaml: the file is empty"),
        (lambda d: _write(d / "s.yaml", "arm:\n  home_deg: [-95, 110, 0, 500, 0, 0, 0]\n"), "--scenario",
         "arm.home_deg[3] (r_elbow): 500.00° is outside the joint's limits"),
    ],
)
def test_bad_simulate_inputs_are_one_line_before_any_work(tmp_path, capsys, make_input, option, message):
    bad = make_input(tmp_path)
    out = tmp_path / "run"
    assert main(["simulate", "--task", "sweep", option, str(bad), "--no-video", "--no-replay", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("icub-drake simulate: error: ") and message.format(bad) in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()


def _write(path, text):
    path.write_text(text)
    return path


def test_simulate_refuses_an_out_that_is_a_file_or_holds_an_earlier_run(tmp_path, capsys):
    args = ["simulate", "--task", "wipe", "--frames", "truth", "--passes", "1", "--no-video", "--no-replay"]
    afile = _write(tmp_path / "afile", "keep me")
    assert main([*args, "--out", str(afile)]) == 2
    assert "--out " + str(afile) + " is a file; expected a run folder" in capsys.readouterr().err
    assert afile.read_text() == "keep me"
    run = tmp_path / "run"
    run.mkdir()
    earlier = {"metrics.json": "{}", "pass_3.png": "x", "notes.txt": "mine"}
    for name, text in earlier.items():
        _write(run / name, text)
    assert main([*args, "--out", str(run)]) == 2
    assert "holds an earlier run (metrics.json, ...); give --overwrite" in capsys.readouterr().err
    assert all((run / name).read_text() == text for name, text in earlier.items())
    # A bad input after --overwrite still loses nothing: the earlier run goes only when the new one is written.
    assert main([*args, "--overwrite", "--scenario", str(_write(tmp_path / "s.yaml", "")), "--out", str(run)]) == 2
    assert all((run / name).read_text() == text for name, text in earlier.items())
    elbow = _write(tmp_path / "elbow.yaml", "arm:\n  home_deg: [-95, 110, 0, 500, 0, 0, 0]\n")  # found at build
    assert main([*args, "--overwrite", "--scenario", str(elbow), "--out", str(run)]) == 2
    assert all((run / name).read_text() == text for name, text in earlier.items())
    assert main([*args, "--overwrite", "--out", str(run)]) == 0
    assert not (run / "pass_3.png").exists() and (run / "pass_1.png").exists()  # never two runs mixed
    assert (run / "notes.txt").read_text() == "mine"  # what the run did not write stays
    assert json.loads((run / "metrics.json").read_text())["passes_requested"] == 1


def test_simulate_names_a_run_killed_before_its_metrics_an_unfinished_one(tmp_path, capsys):
    from icub_drake.commands.simulate import check_out

    run = tmp_path / "run"  # what a SIGKILL between scenario.yaml and metrics.json leaves
    run.mkdir()
    left = {"scenario.yaml": "name: default\n", "dirt.json": "{}", ".pass_1.png.k1ll3d.tmp": "half a png"}
    for name, text in left.items():
        _write(run / name, text)
    args = ["simulate", "--task", "wipe", "--frames", "truth", "--passes", "1", "--no-video", "--no-replay"]
    assert main([*args, "--out", str(run)]) == 2
    assert ("holds an unfinished run (scenario.yaml, ... but no metrics.json: it was killed while writing); give "
            "--overwrite to replace it") in capsys.readouterr().err
    assert all((run / name).read_text() == text for name, text in left.items())
    # --overwrite removes all of it when the new run is written, the hidden temporary too.
    assert sorted(p.name for p in check_out(run, overwrite=True)) == sorted(left)


@pytest.mark.parametrize("extra, message", [
    (["--device", "tpu"], "--device tpu: expected auto, cpu, mps, cuda or cuda:N"),
    (["--threads", "0"], "--threads 0: expected at least 1"),
])
def test_train_refuses_bad_options_before_loading_anything(tmp_path, capsys, extra, message):
    assert main(["train", "--dataset", str(tmp_path / "nowhere"), "--out", str(tmp_path / "m.safetensors"), *extra]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_train_never_replaces_a_checkpoint_that_is_not_its_own(tmp_path, capsys):
    folder = tmp_path / "dir.safetensors"
    folder.mkdir()
    assert main(["train", "--dataset", str(tmp_path), "--out", str(folder)]) == 2
    assert "is a directory; expected a checkpoint path" in capsys.readouterr().err
    theirs = _write(tmp_path / "theirs.safetensors", "weights")
    assert main(["train", "--dataset", str(tmp_path / "nowhere"), "--out", str(theirs)]) == 2
    assert "exists and no theirs.resume.pt is beside it (it is not this run's); give --overwrite" in capsys.readouterr().err
    assert theirs.read_text() == "weights"


def _default_sigint():
    """In the child before exec: SIGINT as a terminal has it (a background job starts with it ignored)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.parametrize("signame", ["SIGTERM", "SIGINT"])
def test_sigterm_or_ctrl_c_stops_simulate_with_a_valid_folder(tmp_path, signame):
    import os
    import signal
    import subprocess
    import sys

    out = tmp_path / "run"
    proc = subprocess.Popen([sys.executable, "-m", "icub_drake.cli", "simulate", "--task", "wipe", "--frames", "truth",
                             "--no-video", "--no-replay", "--out", str(out)], stderr=subprocess.PIPE, text=True,
                            env=os.environ | {"PYTHONWARNINGS": "ignore"}, preexec_fn=_default_sigint)
    # The progress bar past 0 simulated seconds: the episode is running (not still being built).
    seen = _stderr_until(proc, r"\b0\.[1-9]/[\d.]+ sim s|\b[1-9][\d.]*/[\d.]+ sim s", 120)
    proc.send_signal(getattr(signal, signame))
    rest = proc.communicate(timeout=120)[1]
    assert proc.returncode == 130, seen + rest
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "interrupted"


@pytest.mark.parametrize("signame", ["SIGTERM", "SIGINT"])
def test_sigterm_or_ctrl_c_stops_demos_with_the_manifest_up_to_date(tmp_path, signame):
    import os
    import signal
    import subprocess
    import sys

    from icub_drake.demonstrations.dataset import is_done

    out = tmp_path / "ds"
    proc = subprocess.Popen([sys.executable, "-m", "icub_drake.cli", "demos", "--count", "40", "--seed", "0",
                             "--out", str(out), "--workers", "1"], stderr=subprocess.PIPE, text=True,
                            env=os.environ | {"PYTHONWARNINGS": "ignore"}, preexec_fn=_default_sigint)
    seen = _stderr_until(proc, r"demos:\s+\d+%\|[^|]*\|\s+[3-9]/40", 180)
    proc.send_signal(getattr(signal, signame))
    rest = proc.communicate(timeout=120)[1]
    assert proc.returncode == 130, seen + rest
    manifest = json.loads((out / "manifest.json").read_text())
    marked = {d["id"] for d in manifest["demos"] if d["done"]}
    on_disk = {d["id"] for d in manifest["demos"] if (out / "demos" / d["id"]).exists() and is_done(out / "demos" / d["id"])}
    assert len(marked) >= 3 and marked == on_disk and not manifest["complete"]


def _stderr_until(proc, pattern: str, timeout_s: float) -> str:
    """What `proc` wrote to stderr until `pattern` appears in it, it ends, or `timeout_s` passes."""
    import re
    import time

    seen, deadline = "", time.monotonic() + timeout_s
    while not re.search(pattern, seen) and time.monotonic() < deadline:
        char = proc.stderr.read(1)
        if not char:  # the command ended
            break
        seen += char
    return seen


def _failing_command(exc):
    def run(args):
        raise exc

    return run


@pytest.mark.parametrize("exc, status, words", [
    (RuntimeError("the plant state is not finite"), 1, "internal error: RuntimeError: the plant state is not finite (rerun with --debug"),
    (PermissionError(13, "Permission denied", "/root/x"), 2, "error: [Errno 13] Permission denied: '/root/x'"),
    (ValueError("--count 3: expected an even number"), 2, "error: --count 3: expected an even number"),
])
def test_errors_are_one_line_and_debug_shows_the_traceback(monkeypatch, capsys, exc, status, words):
    import icub_drake.commands.summarise as summarise

    monkeypatch.setattr(summarise, "run", _failing_command(exc))
    assert main(["summarise", "somewhere"]) == status
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err and "Traceback" not in err
    for argv in (["--debug", "summarise", "somewhere"], ["summarise", "somewhere", "--debug"]):
        with pytest.raises(type(exc)):
            main(argv)


def test_demos_refuses_an_out_that_is_a_file(tmp_path, capsys):
    afile = tmp_path / "notes.txt"
    afile.write_text("mine")
    assert main(["demos", "--count", "2", "--workers", "1", "--no-progress", "--out", str(afile)]) == 2
    assert "is a file; expected a dataset folder" in capsys.readouterr().err
    assert afile.read_text() == "mine"


def test_a_diverged_episode_or_a_campaign_with_failed_rows_exits_with_status_3(tmp_path, monkeypatch, capsys):
    import icub_drake.evaluate
    import icub_drake.simulate
    from icub_drake.evaluate import CampaignResult

    def diverging(*args, **kwargs):
        return {"passes": [], "status": "diverged: the plant state is not finite at t = 7.2 s"}

    monkeypatch.setattr(icub_drake.simulate, "simulate_episode", diverging)
    assert main(["simulate", "--task", "wipe", "--frames", "truth", "--out", str(tmp_path / "run")]) == 3

    def campaign(config, out, command="", progress=True):
        from pathlib import Path

        Path(out).mkdir(parents=True, exist_ok=True)
        (Path(out) / "summary.md").write_text("summary\n")
        return CampaignResult(planned=2, skipped=0, ran=2, summaries=[{"diverged": 0, "failed": 1}])

    monkeypatch.setattr(icub_drake.evaluate, "run_campaign", campaign)
    args = ["evaluate", "--task", "wipe", "--episodes", "2", "--conditions", "truth", "--out", str(tmp_path / "c")]
    assert main(args) == 3
    assert "1 episodes diverged or failed" in capsys.readouterr().out


def test_one_name_per_option_and_no_progress_on_every_long_command():
    from icub_drake.cli import build_parser

    parser = build_parser()
    args = parser.parse_args(["simulate", "--task", "wipe", "--ckpt", "net.safetensors", "--no-progress", "--out", "o"])
    assert args.checkpoint == "net.safetensors" and args.no_progress
    assert parser.parse_args(["simulate", "--task", "wipe", "--checkpoint", "a", "--out", "o"]).checkpoint == "a"
    for argv in (["evaluate", "--task", "wipe", "--episodes", "1", "--out", "o"], ["demos", "--out", "o"],
                 ["train", "--dataset", "d", "--out", "o.safetensors"], ["tpgmm-study", "--synthetic", "--out", "o"]):
        assert parser.parse_args([*argv, "--no-progress"]).no_progress, argv


def test_every_option_of_every_command_has_help_that_shows_its_default():
    import argparse

    from icub_drake.cli import build_parser

    (commands,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    missing = []
    for name, parser in commands.choices.items():
        for action in parser._actions:
            if isinstance(action, argparse._HelpAction) or action.dest == "debug":
                continue
            flag = action.option_strings[0] if action.option_strings else action.dest
            if not action.help:
                missing.append(f"{name} {flag}: no help")
            elif action.default is not None and action.default is not False and action.default != [] \
                    and "default" not in action.help:
                missing.append(f"{name} {flag}: default {action.default!r} not in its help")
    assert not missing, missing


def test_compare_pairs_two_campaigns_by_seed(tmp_path, capsys):
    from icub_drake.campaign.results import append_row, columns

    cols = columns(3)
    for name, offset in (("a", 0.0), ("b", 0.2)):
        (tmp_path / name).mkdir()
        for seed in range(5):
            for condition, gain in (("cnn", 0.0), ("truth", 0.1)):
                append_row(tmp_path / name / "episodes.csv",
                           {"task": "sweep", "condition": condition, "seed": seed, "status": "complete", "error": "",
                            "pass1": 0.5, "pass2": 0.6, "pass3": 0.7 - offset + gain}, cols)
    append_row(tmp_path / "b" / "episodes.csv", {"task": "sweep", "condition": "cnn", "seed": 9, "status": "failed",
                                                  "error": "lost"}, cols)
    assert main(["compare", str(tmp_path / "a"), str(tmp_path / "b")]) == 0
    out = capsys.readouterr().out
    assert "| sweep | cnn | 5 (0–4) | 50.0% / 60.0% / 70.0% | 50.0% / 60.0% / 50.0% | +20.0 points (+20.0 to +20.0) |" in out
    assert main(["compare", str(tmp_path / "a"), str(tmp_path / "a"), "--pair", "cnn,truth"]) == 0
    paired = capsys.readouterr().out
    assert "| sweep | cnn / truth | 5 (0–4) |" in paired and "-10.0 points (-10.0 to -10.0)" in paired
    assert main(["compare", str(tmp_path / "a"), str(tmp_path / "nowhere")]) == 2
    assert "episodes.csv: not found" in capsys.readouterr().err


def test_demo_says_where_each_picture_and_video_of_an_episode_is(tmp_path):
    from icub_drake.commands.demo import _pictures

    for name in ("episode.mp4", "pass_1.png", "pass_2.png", "metrics.json"):
        (tmp_path / name).write_bytes(b"x" * 10)
    shown = _pictures(tmp_path)
    assert [p.name for p, _ in shown] == ["episode.mp4", "pass_1.png", "pass_2.png"]
    assert "H.264" in shown[0][1] and "look 2" in shown[2][1]
    from icub_drake.commands.demo import _size

    assert (_size(45_000), _size(17_000_000)) == ("45 kB", "17.0 MB")


def test_simulate_with_a_random_appearance_writes_the_drawn_scene(tmp_path, capsys):
    import yaml

    out = tmp_path / "run"
    assert main(["simulate", "--task", "wipe", "--seed", "4", "--passes", "1", "--frames", "truth", "--appearance",
                 "random", "--no-video", "--no-replay", "--no-progress", "--out", str(out)]) == 0
    scene = yaml.safe_load((out / "scenario.yaml").read_text())
    assert scene["appearance"]["lights"] and scene["fixed_joints_deg"]["neck_pitch"] != -35.0
    assert json.loads((out / "metrics.json").read_text())["status"] == "complete"
    assert main(["simulate", "--task", "wipe", "--appearance", "marble", "--out", str(tmp_path / "x")]) == 2
    assert "--appearance 'marble': expected families among" in capsys.readouterr().err

"""End to end: a short episode through `simulate_episode` and the CLI, and its bad inputs."""

import json

import numpy as np
import pytest

from icub_drake.cli import main
from icub_drake.dirt.spec import DirtSpec, Scribble, save_dirt_spec
from icub_drake.robot.pass_plan import PassTiming
from icub_drake.simulate import simulate_episode
from icub_drake.truth_frames import TruthEstimator, teacher_tp_gmms

# A short pass: 5.7 s of simulated time.
SHORT = PassTiming(look=0.2, approach=1.5, descend=0.6, lift=0.4, ret=1.0, max_path=2.0)
# A pass of 2.2 s, for the tests that need a pass done but not what it wiped (each video frame costs ~0.3 s).
BRIEF = PassTiming(look=0.2, approach=0.5, descend=0.3, lift=0.2, ret=0.5, min_path=0.5, max_path=0.5)
DESIGN_KEYS = {"task_true", "task_predicted", "passes", "final", "sim_time_s", "wall_time_s", "realtime_factor",
               "seed", "scenario", "package_version"}
PASS_KEYS = {"lentils_off_table_fraction", "max_contact_force_N", "mean_contact_force_N", "tracking_error_rms_m",
             "frames_predicted"}


@pytest.fixture(scope="module")
def models(scenario):
    return teacher_tp_gmms(12, scenario.table.xyz[2], seed=3)


def small_scribble():
    stroke = np.array([[-0.23, 0.12], [-0.22, 0.13], [-0.21, 0.15]])
    return DirtSpec("wipe", scribble=Scribble((stroke,), 0.006))


def test_a_short_wipe_episode_removes_ink_and_writes_a_complete_run(tmp_path, scenario, models):
    out = tmp_path / "run"
    estimator = TruthEstimator("wipe", scenario.table.xyz[2], seed=0)
    metrics = simulate_episode(scenario, small_scribble(), estimator, True, models, passes=1, out=out, timing=SHORT,
                               progress=False)
    assert DESIGN_KEYS <= set(metrics) and metrics["status"] == "complete"
    (p,) = metrics["passes"]
    assert PASS_KEYS | {"ink_removed_fraction"} <= set(p)
    assert p["ink_removed_fraction"] > 0.3
    assert 0 < p["max_contact_force_N"] < 20 and p["arm_table_contact_samples"] == 0
    assert metrics["sim_time_s"] == pytest.approx(SHORT.period)
    on_disk = json.loads((out / "metrics.json").read_text())
    assert on_disk["passes"][0]["ink_removed_fraction"] == p["ink_removed_fraction"]
    for name in ("pass_1.png", "look_1.png", "episode.mp4", "replay.html", "scenario.yaml", "dirt.json"):
        assert (out / name).stat().st_size > 0, name
    import cv2

    assert cv2.imread(str(out / "look_1.png")).shape == (240, 320, 3)  # the estimator's input, as it got it
    assert "<html" in (out / "replay.html").read_text()[:2000].lower()
    assert not list(out.glob(".*"))
    import imageio_ffmpeg

    reader = imageio_ffmpeg.read_frames(str(out / "episode.mp4"))
    meta = next(reader)
    assert meta["codec"] == "h264" and meta["fps"] == 10.0, meta  # plays in browsers and notebooks
    frames = [np.frombuffer(f, np.uint8).reshape(meta["size"][1], meta["size"][0], 3) for f in reader]
    assert len(frames) == pytest.approx(10 * SHORT.period, abs=1.5) and frames[-1].std() > 10
    assert meta["size"] == (1440, 360)  # the eye with its plan, the overview, the close-up: 480 × 360 each

    def ink_pixels(rgb, panel):  # the red marker on the grey table, as a video camera shows it
        r, g, b = (rgb[:, 480 * panel:480 * (panel + 1), i].astype(int) for i in range(3))
        return int(((r > g + 40) & (r > b + 40)).sum())

    for panel, least in ((1, 10), (2, 40)):  # the ink shows in the overview and larger in the close-up, and fades
        first, last = ink_pixels(frames[0], panel), ink_pixels(frames[-1], panel)
        assert first > least and last < 0.5 * first, (panel, first, last)
    eye = frames[len(frames) // 2][:, :480].astype(int)
    assert ((eye[..., 2] > 200) & (eye[..., 0] < 60) & (eye[..., 1] < 60)).sum() > 10  # the final frame's blue circle
    from meshcat_replay import animated_property, shown_at

    tracks = animated_property((out / "replay.html").read_text(), "/dirt/ink")
    at_start, at_end = shown_at(tracks, 0.0), shown_at(tracks, SHORT.period)
    assert at_start > 5 and at_end < 0.7 * at_start, (at_start, at_end)  # the replay's ink patches fade


def test_frames_out_of_reach_are_a_line_of_their_own_and_a_field_of_the_metrics(scenario, models, capsys):
    import warnings

    class FarOff:
        """Frames beyond the arm's reach (x −0.40 m, the table's far side): the trajectory source clips them."""

        def __call__(self, rgb, dirt=None):
            return "wipe", np.array([[-0.40, 0.05, 0.0], [-0.38, 0.10, 0.5], [-0.36, 0.15, 1.0]])

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        metrics = simulate_episode(scenario, small_scribble(), FarOff(), False, models, passes=1, timing=BRIEF,
                                   progress=True)
    assert not [w for w in caught if issubclass(w.category, RuntimeWarning)], [str(w.message) for w in caught]
    lines = [line for line in capsys.readouterr().err.splitlines() if "clipped to it" in line]
    assert len(lines) == 1 and lines[0].startswith("pass 1: predicted frames [[-0.4, 0.05], "), lines
    assert metrics["passes_clipped"] == [1] and metrics["passes"][0]["path_clipped"]


def test_the_replays_meshcat_does_not_announce_a_server_nobody_waits_for(caplog):
    import logging

    from icub_drake.simulate import _replay_meshcat

    with caplog.at_level(logging.INFO, logger="drake"):
        meshcat = _replay_meshcat()
        restored = logging.getLogger("drake").level == logging.INFO  # what the episode's Drake then logs at
    assert meshcat.port() > 0 and not [r for r in caplog.records if "listening" in r.getMessage()], caplog.text
    assert restored


def test_interrupting_an_episode_leaves_a_valid_partial_run(tmp_path, scenario, models):
    class Interrupt:
        """Raises KeyboardInterrupt (as Ctrl-C does) on the second look, i.e. after pass 1."""

        def __init__(self):
            self.inner = TruthEstimator("wipe", scenario.table.xyz[2], seed=0)
            self.calls = 0

        def __call__(self, rgb, dirt):
            self.calls += 1
            if self.calls == 2:
                raise KeyboardInterrupt
            return self.inner(rgb, dirt)

    out = tmp_path / "run"
    # The first pass may leave the small scribble clean; the second look must still ask the estimator.
    metrics = simulate_episode(scenario, small_scribble(), Interrupt(), True, models, passes=2, out=out, timing=BRIEF,
                               progress=False, video=False, replay=False, skip_clean=False)
    assert metrics["status"] == "interrupted"
    written = json.loads((out / "metrics.json").read_text())
    assert written["status"] == "interrupted" and len(written["passes"]) == 1


def test_an_episode_that_fails_leaves_no_half_written_video(tmp_path, scenario, models):
    class Broken:
        """An estimator that fails on the second look, after a pass of video was streamed."""

        def __init__(self):
            self.inner, self.calls = TruthEstimator("wipe", scenario.table.xyz[2], seed=0), 0

        def __call__(self, rgb, dirt):
            self.calls += 1
            if self.calls == 2:
                raise ValueError("broken estimator")
            return self.inner(rgb, dirt)

    out = tmp_path / "run"
    with pytest.raises(ValueError, match="broken estimator"):
        simulate_episode(scenario, small_scribble(), Broken(), True, models, passes=2, out=out, timing=BRIEF,
                         progress=False, replay=False, skip_clean=False)
    assert not out.exists() or not list(out.iterdir()), list(out.iterdir())


@pytest.mark.parametrize(
    "content, message",
    [
        ("{", "not valid JSON"),
        ('{"task": "wipe", "scribble": {"strokes": []}}', "expected at least one stroke"),
        ('{"task": "wipe", "scribble": {"strokes": [[[-0.5, 0.1], [-0.5, 0.12]]]}}', "outside the workspace"),
    ],
)
def test_simulate_rejects_a_bad_dirt_spec_in_one_line(tmp_path, capsys, content, message):
    spec = tmp_path / "dirt.json"
    spec.write_text(content)
    code = main(["simulate", "--task", "wipe", "--dirt", str(spec), "--frames", "truth", "--out", str(tmp_path / "r")])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("icub-drake simulate: error:") and message in err
    assert not (tmp_path / "r").exists()


def test_simulate_rejects_lentils_already_in_the_bin(tmp_path, capsys):
    spec = tmp_path / "dirt.json"
    spec.write_text('{"task": "sweep", "lentils": [[-0.21, 0.12]], "binned": [[-0.12, 0.12]]}')
    code = main(["simulate", "--task", "sweep", "--dirt", str(spec), "--frames", "truth", "--out", str(tmp_path / "r")])
    err = capsys.readouterr().err
    assert code == 2 and "binned: an episode starts with an empty bin, got 1 lentils in it" in err
    assert not (tmp_path / "r").exists()


def test_simulate_names_a_missing_model_file(tmp_path, capsys):
    save_dirt_spec(small_scribble(), tmp_path / "dirt.json")
    code = main(["simulate", "--task", "wipe", "--dirt", str(tmp_path / "dirt.json"), "--frames", "truth",
                 "--tpgmm", str(tmp_path / "none.npz"), "--out", str(tmp_path / "r")])
    assert code == 2 and "TP-GMM file" in capsys.readouterr().err


def test_simulate_names_a_task_mismatch(tmp_path, capsys):
    save_dirt_spec(small_scribble(), tmp_path / "dirt.json")
    code = main(["simulate", "--task", "sweep", "--dirt", str(tmp_path / "dirt.json"), "--frames", "truth",
                 "--out", str(tmp_path / "r")])
    assert code == 2 and "holds a 'wipe' spec but --task is 'sweep'" in capsys.readouterr().err


def test_a_state_that_blows_up_ends_the_episode_as_diverged_not_as_an_abort(scenario, models):
    # A lentil's NaN used to reach Drake's gravity compensation, whose SetPositions aborts the process.
    from pydrake.systems.analysis import Simulator

    from icub_drake.episode import NOT_FINITE, build_episode, watch_for_divergence

    spec = DirtSpec("sweep", lentils=np.array([[-0.23, 0.10], [-0.22, 0.15], [-0.21, 0.12]]))
    episode = build_episode(scenario, spec, TruthEstimator("sweep", scenario.table.xyz[2], seed=0), models,
                            uses_dirt=True, timing=SHORT)
    simulator = Simulator(episode.diagram, episode.context)
    watch_for_divergence(episode, simulator)
    simulator.Initialize()
    simulator.AdvanceTo(0.05)
    plant_context = episode.station.plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    state = plant_context.get_mutable_discrete_state(0).get_mutable_value()
    state[-1] = np.nan  # a lentil's velocity, as a step that blew up leaves it
    # The monitor runs after every step and at the end of Initialize: the latter lets the test hand it
    # the blown-up state without stepping on it first.
    with pytest.raises(RuntimeError, match=NOT_FINITE):
        simulator.Initialize()


def test_the_result_line_of_an_episode_that_ended_in_its_first_pass():
    # `icub-drake simulate --task sweep --seed 1` with the shipped CNN diverges at 7.2 s, in pass 1: the
    # command used to fail on max() of no passes instead of reporting it.
    from icub_drake.commands.simulate import summary_line

    diverged = {"passes": [], "status": "diverged: the plant state is not finite at t = 7.246 s", "realtime_factor": 0.3}
    assert summary_line("sweep", diverged) == "sweep: no pass completed; diverged: the plant state is not finite at t = 7.246 s"
    done = {"passes": [{"lentils_in_bin_fraction": 0.5, "max_contact_force_N": 3.0},
                       {"lentils_in_bin_fraction": 0.9, "max_contact_force_N": 4.0}],
            "status": "complete", "realtime_factor": 0.42}
    assert summary_line("sweep", done) == ("sweep: lentils_in_bin_fraction after each pass: 50%, 90%; 2 passes made; peak force 4.0 N; "
                                           "0.42x real time; complete")


def faint_scribble():
    """Ink at 0.01 of a pen line: a trace the eye reads as a clean table (clean_table.CHROMA)."""
    stroke = np.array([[-0.23, 0.12], [-0.22, 0.13], [-0.21, 0.15]])
    return DirtSpec("wipe", scribble=Scribble((stroke,), 0.006, 0.01))


class Refusing:
    """An estimator that must not be asked: the table is clean."""

    def __call__(self, rgb, dirt=None):
        raise AssertionError("the estimator was asked to plan for a clean table")


def test_a_clean_table_skips_every_pass_and_auto_stops_at_the_first_look(scenario, models):
    fixed = simulate_episode(scenario, faint_scribble(), Refusing(), False, models, passes=3, timing=SHORT, progress=False)
    assert fixed["status"] == "complete" and fixed["passes_used"] == 0 and fixed["passes_requested"] == 3
    assert [p["skipped"] for p in fixed["passes"]] == [True] * 3 and fixed["task_predicted"] == ["none"] * 3
    assert fixed["sim_time_s"] < 0.01  # the arm rests and nothing moves: the skipped passes are not simulated
    auto = simulate_episode(scenario, faint_scribble(), Refusing(), False, models, passes="auto", timing=SHORT, progress=False)
    assert len(auto["passes"]) == 1 and auto["passes_used"] == 0 and auto["passes_requested"] == "auto (at most 6)"
    with pytest.raises(ValueError, match="passes = 0"):
        simulate_episode(scenario, faint_scribble(), Refusing(), False, models, passes=0)


def test_more_passes_than_the_limit_are_refused_before_any_work(scenario, models):
    with pytest.raises(ValueError, match=r"passes = 7; expected .* at most 6"):
        simulate_episode(scenario, faint_scribble(), Refusing(), False, models, passes=7)


def test_auto_passes_look_again_until_the_table_is_clean(scenario, models):
    # A tiny blob: the first wipe clears it, the second look sees a clean table and the episode ends.
    blob = DirtSpec("wipe", scribble=Scribble((np.array([[-0.23, 0.12], [-0.228, 0.125]]),), 0.006))
    estimator = TruthEstimator("wipe", scenario.table.xyz[2], seed=0)
    metrics = simulate_episode(scenario, blob, estimator, True, models, passes="auto", timing=SHORT, progress=False)
    assert metrics["passes_used"] >= 1 and metrics["passes"][-1]["skipped"]
    assert metrics["passes"][-1]["ink_removed_fraction"] > 0.9
    assert len(metrics["passes"]) == metrics["passes_used"] + 1 <= 6


def test_simulate_passes_auto_on_the_command_line(tmp_path):
    from icub_drake.commands.simulate import passes_arg

    assert passes_arg("auto") == "auto" and passes_arg("4") == 4
    for bad in ("0", "-1", "many"):
        with pytest.raises(Exception, match="at least 1 or 'auto'"):
            passes_arg(bad)

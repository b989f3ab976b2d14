"""`icub-drake evaluate`: Wilson intervals, the CSV, the summary, a tiny real campaign, resuming after a
kill, the executors' failure handling, the CLI's bad inputs, and Ray (where installed)."""

import dataclasses
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from icub_drake.campaign import results
from icub_drake.campaign.episode import BlindEstimator, EpisodeJob, centred, mean_frames, run_episode
from icub_drake.campaign.executors import LocalProcesses, run_jobs
from icub_drake.campaign.summary import (cleaned_vs_pass_png, median_interval, summarise, summary_markdown,
                                         wilson_interval)
from icub_drake.cli import main
from icub_drake.dirt.spec import WORKSPACE
from icub_drake.evaluate import DEFAULT_CHECKPOINT, CampaignConfig, run_campaign

TIMING_COLUMNS = ("realtime_factor", "wall_time_s")  # the only figures that differ between identical runs


# --- Wilson interval -------------------------------------------------------------------------------------

@pytest.mark.parametrize("successes, n, expected", [
    # Closed forms at z = 1.96: 0/n -> (0, z²/(n+z²)); n/n -> (n/(n+z²), 1); 5/10 -> 0.5 ∓ z√(n/4+z²/4)/(n+z²).
    (0, 10, (0.0, 0.2775401688)),
    (5, 10, (0.2365895936, 0.7634104064)),
    (10, 10, (0.7224598312, 1.0)),
])
def test_wilson_interval_matches_its_closed_forms(successes, n, expected):
    assert wilson_interval(successes, n) == pytest.approx(expected, abs=1e-9)


def test_wilson_interval_agrees_with_scipy():
    from scipy.stats import binomtest, norm

    for k, n in [(3, 20), (1, 1), (17, 30), (0, 3)]:
        ci = binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
        assert wilson_interval(k, n, z=norm.ppf(0.975)) == pytest.approx((ci.low, ci.high), abs=1e-12)


@pytest.mark.parametrize("successes, n, message", [(0, 0, r"n = 0; expected an integer number of trials >= 1"),
                                                   (11, 10, r"successes = 11; expected an integer in \[0, n = 10\]"),
                                                   (-1, 10, "successes = -1")])
def test_wilson_interval_names_bad_counts(successes, n, message):
    with pytest.raises(ValueError, match=message):
        wilson_interval(successes, n)


# --- rows, CSV, summary (pure) ---------------------------------------------------------------------------

def fake_metrics(task, cleaned, status="complete", predicted=None):
    key = results.TASK_KEY[task]
    passes = [{key: c, "lentils_off_table_fraction": 0.01 * k, "max_contact_force_N": 8.0 + k,
               "mean_contact_force_N": 5.0, "tracking_error_rms_m": 0.002 + 0.001 * k, "arm_table_contact_samples": k}
              for k, c in enumerate(cleaned)]
    return {"status": status, "passes": passes, "task_predicted": predicted or [task] * len(cleaned),
            "realtime_factor": 1.5, "wall_time_s": 12.0}


def test_a_row_summarises_the_metrics_of_its_passes():
    metrics = fake_metrics("wipe", [0.5, 0.8, 0.97], predicted=["wipe", "sweep", "wipe"])
    row = results.row_from_metrics("wipe", "cnn", 4, metrics)
    assert row["pass1"] == 0.5 and row["pass3"] == 0.97 and row["status"] == "complete" and row["error"] == ""
    assert row["max_force_N"] == 10.0 and row["tracking_rms_mm"] == pytest.approx(4.0)
    assert row["arm_table_contacts"] == 3 and row["off_table"] == 0.02 and row["task_correct"] is False
    skipped = results.row_from_metrics("sweep", "cnn", 4, fake_metrics("sweep", [0.8, 1.0, 1.0], predicted=["sweep", "sweep", "none"]))
    assert skipped["task_correct"] is True  # a pass skipped on a clean table reads no task
    from icub_drake.systems.frame_estimator import NOTHING

    assert results.SKIPPED == NOTHING
    diverged = results.row_from_metrics("sweep", "truth", 1, fake_metrics("sweep", [0.3], "diverged: contact\nblew up"))
    assert diverged["status"] == "diverged" and diverged["error"] == "contact blew up" and "pass2" not in diverged


def test_the_csv_round_trips_and_ignores_then_repairs_a_partial_last_line(tmp_path):
    path, cols = tmp_path / "episodes.csv", results.columns(3)
    rows = [results.row_from_metrics("wipe", "cnn", 0, fake_metrics("wipe", [0.5, 0.8, 0.97])),
            results.failed_row("wipe", "cnn", 1, 'ValueError: bad, "quoted"\nacross lines', 2.5)]
    for row in rows:
        results.append_row(path, row, cols)
    text = path.read_text()
    assert text.count("\n") == 3 and text.startswith(",".join(cols) + "\n")
    with open(path, "a") as f:
        f.write("wipe,cnn,2,compl")  # a write cut short
    back = results.read_episodes(path, cols)
    assert [results.key(r) for r in back] == [("wipe", "cnn", 0), ("wipe", "cnn", 1)]
    assert back[0]["pass3"] == 0.97 and back[0]["task_correct"] is True and back[0]["seed"] == 0
    assert back[1]["error"] == 'ValueError: bad, "quoted" across lines' and back[1]["pass1"] is None
    assert results.repair(path) == len("wipe,cnn,2,compl") and path.read_text() == text
    results.rewrite(tmp_path / "again.csv", back, cols)
    assert (tmp_path / "again.csv").read_text() == text  # typed rows write back byte for byte


def test_reading_names_another_header_and_a_broken_row(tmp_path):
    path = tmp_path / "episodes.csv"
    path.write_text("task,seed\nwipe,0\n")
    with pytest.raises(results.ResultsError, match=r"has columns \['task', 'seed'\]; expected \['task', 'condition'"):
        results.read_episodes(path, results.columns(3))
    path.write_text(",".join(results.columns(3)) + "\nwipe,cnn,0\n")
    with pytest.raises(results.ResultsError, match="line 2 has 3 fields; expected 16"):
        results.read_episodes(path, results.columns(3))
    path.unlink()
    cols = results.columns(3)
    for seed in (0, 1, 0):  # a row pasted twice: a summary would count 3 episodes of a 2-episode campaign
        results.append_row(path, results.row_from_metrics("wipe", "cnn", seed, fake_metrics("wipe", [0.5, 0.8, 0.97])), cols)
    with pytest.raises(results.ResultsError, match=r"line 4 repeats the episode \('wipe', 'cnn', 0\) of line 2"):
        results.read_episodes(path, cols)


def synthetic_rows():
    rows = []
    # wipe/truth: 6 of 10 clean >= 95 %, 2 complete short of it, 1 diverged, 1 failed.
    for seed, final in enumerate([0.96, 0.99, 0.95, 0.97, 1.0, 0.98, 0.90, 0.80]):
        rows.append(results.row_from_metrics("wipe", "truth", seed, fake_metrics("wipe", [0.7, 0.9, final])))
    rows.append(results.row_from_metrics("wipe", "truth", 8, fake_metrics("wipe", [0.99], "diverged: boom")))
    rows.append(results.failed_row("wipe", "truth", 9, "TimeoutError: timed out"))
    # sweep/blind: 0.90 is a success (>=), 0.89 is not.
    for seed, final in enumerate([0.90, 0.89]):
        rows.append(results.row_from_metrics("sweep", "blind", seed, fake_metrics("sweep", [0.5, 0.6, final])))
    return rows


def test_summary_counts_successes_with_wilson_intervals_and_reports_failures(tmp_path):
    path, cols = tmp_path / "episodes.csv", results.columns(3)
    for row in synthetic_rows():
        results.append_row(path, row, cols)
    wipe, sweep = summarise(results.read_episodes(path, cols), passes=3)
    assert (wipe["task"], wipe["condition"], wipe["n"], wipe["complete"], wipe["diverged"], wipe["failed"]) == \
        ("wipe", "truth", 10, 8, 1, 1)
    assert wipe["successes"] == 6 and wipe["success_ci95"] == pytest.approx(list(wilson_interval(6, 10)))
    assert wipe["cleaned"][2]["median"] == pytest.approx(0.965) and wipe["cleaned"][0]["mean"] == pytest.approx(0.7)
    assert wipe["cleaned"][2]["n"] == 8  # over complete episodes only
    assert wipe["task_accuracy"] == 1.0 and wipe["max_force_N"]["max"] == 10.0
    assert [f["seed"] for f in wipe["not_complete"]] == [8, 9]
    assert (sweep["n"], sweep["successes"]) == (2, 1)
    md = summary_markdown([wipe, sweep], 3, "icub-drake evaluate --task both")
    assert md.startswith("`icub-drake evaluate --task both`\n")
    assert "| wipe | truth | 10 | 6 (60%; 31%–83%) | 0.700 (0.700) |" in md
    assert "- wipe / truth / seed 9: failed — TimeoutError: timed out" in md
    lo, hi = wipe["cleaned_last_median_ci95"]
    values = [r["pass3"] for r in results.read_episodes(path, cols) if r["task"] == "wipe" and r["status"] == "complete"]
    assert min(values) <= lo <= wipe["cleaned"][2]["median"] <= hi <= max(values)
    assert f"wipe / truth 96.5% ({lo:.1%}–{hi:.1%})" in md
    png = cleaned_vs_pass_png(results.read_episodes(path, cols), 3)
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000


def test_the_median_interval_is_seeded_and_narrows_with_more_episodes():
    rng = np.random.default_rng(1)
    few, many = rng.uniform(0.6, 1.0, 20), rng.uniform(0.6, 1.0, 500)
    assert median_interval(few) == median_interval(list(few))  # repeatable
    (a, b), (c, d) = median_interval(few), median_interval(many)
    assert a < np.median(few) < b and c < np.median(many) < d and d - c < b - a
    assert median_interval([0.9]) is None and median_interval([None, float("nan")]) is None


def test_blind_frames_average_headings_on_the_circle_and_sit_at_the_workspace_centre():
    poses = np.array([[[-0.2, 0.1, np.pi - 0.1], [-0.21, 0.12, 0.0], [-0.22, 0.14, 0.5]],
                      [[-0.3, 0.2, -np.pi + 0.1], [-0.23, 0.14, 0.2], [-0.24, 0.16, 0.7]]])
    mean = mean_frames(poses)
    assert abs(abs(mean[0, 2]) - np.pi) < 1e-12  # ±π, not the arithmetic mean 0
    assert mean[1, :2] == pytest.approx([-0.22, 0.13]) and mean[2, 2] == pytest.approx(0.6)
    frames = centred(mean, WORKSPACE.center)
    assert frames[:, :2].mean(0) == pytest.approx(WORKSPACE.center) and np.array_equal(frames[:, 2], mean[:, 2])
    blind = BlindEstimator("sweep", frames)
    task, out = blind(np.zeros((240, 320, 3), np.uint8), None)
    assert task == "sweep" and np.array_equal(out, frames)
    with pytest.raises(ValueError, match=r"shape \(2, 3\).*expected finite \(3, 3\)"):
        BlindEstimator("wipe", np.zeros((2, 3)))


# --- executors: failures become rows ---------------------------------------------------------------------

def _hang(job):
    time.sleep(600)


def _die(job):
    os._exit(3)


def test_a_hung_episode_is_killed_and_a_dead_worker_is_a_failed_row():
    rows = []
    job = EpisodeJob("wipe", "truth", 0, 1, "none.npz")
    run_jobs([job], LocalProcesses(1, target=_hang), lambda j, r: rows.append(r), episode_timeout=2.0, poll_s=0.2)
    run_jobs([dataclasses.replace(job, seed=1)], LocalProcesses(1, target=_die), lambda j, r: rows.append(r))
    assert [(r["seed"], r["status"]) for r in rows] == [(0, "failed"), (1, "failed")]
    assert "timed out after 2 s and was killed" in rows[0]["error"]
    assert "died (exit code 3)" in rows[1]["error"]


def test_an_episode_that_raises_is_a_failed_row_naming_the_error():
    row = run_episode(EpisodeJob("wipe", "cnn", 0, 1, "none.npz", checkpoint="missing.safetensors"))
    assert row["status"] == "failed" and row["error"].startswith("FileNotFoundError: checkpoint missing.safetensors")


# --- campaigns -------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def quick_tpgmm(tmp_path_factory, scenario):
    from icub_drake.perception.evaluation import save_tpgmms
    from icub_drake.truth_frames import teacher_tp_gmms

    z = scenario.table.xyz[2]
    path = tmp_path_factory.mktemp("models") / "quick.npz"
    save_tpgmms(path, teacher_tp_gmms(12, z, seed=3), z, {"wipe": np.arange(12), "sweep": np.arange(12)})
    return path


@pytest.fixture(scope="module")
def tiny(quick_tpgmm):
    """Config of the tiny campaign: 2 wipe episodes, truth and blind, 1 short pass, 1 worker."""
    return CampaignConfig(tasks=("wipe",), episodes=2, conditions=("truth", "blind"), passes=1, workers=1,
                          tpgmm=str(quick_tpgmm), timing="short")


@pytest.fixture(scope="module")
def campaign(tmp_path_factory, tiny):
    out = tmp_path_factory.mktemp("campaign") / "c"
    result = run_campaign(tiny, out, command="icub-drake evaluate (tiny)", progress=False)
    return out, result, results.read_episodes(out / "episodes.csv", results.columns(1))


def same_figures(a, b):
    return all(a[k] == b[k] or (isinstance(a[k], float) and math.isnan(a[k]) and math.isnan(b[k]))
               for k in a if k not in TIMING_COLUMNS)


class InstantExecutor:
    """No simulation: every job finishes at once with `make_row(job)`; records what it was given."""

    capacity = 1

    def __init__(self, make_row):
        self.make_row, self.jobs, self._flight = make_row, [], {}

    def submit(self, job):
        self.jobs.append(job)
        self._flight[job.key] = (job, time.monotonic())

    def running(self):
        return dict(self._flight)

    def wait(self, timeout):
        done = [(job, self.make_row(job)) for job, _ in self._flight.values()]
        self._flight.clear()
        return done

    def cancel(self, job):
        self._flight.pop(job.key)

    def close(self):
        self._flight.clear()


def test_a_tiny_campaign_writes_a_row_per_episode_and_its_summary(campaign, tiny):
    out, result, rows = campaign
    assert (result.planned, result.skipped, result.ran, result.interrupted) == (4, 0, 4, False)
    assert sorted(results.key(r) for r in rows) == [("wipe", c, s) for c in ("blind", "truth") for s in (0, 1)]
    assert all(r["status"] == "complete" and 0 < r["pass1"] <= 1 and r["pass2"] is None for r in rows)
    assert all(0 < r["max_force_N"] < 20 and r["task_correct"] for r in rows)
    # The teacher's frames on the scribble itself clean more than frames that ignore where it is.
    by = {c: np.mean([r["pass1"] for r in rows if r["condition"] == c]) for c in ("truth", "blind")}
    assert by["truth"] > by["blind"] + 0.1, by
    groups = json.loads((out / "summary.json").read_text())["groups"]
    assert [(g["condition"], g["n"]) for g in groups] == [("truth", 2), ("blind", 2)]
    assert (out / "summary.md").read_text().startswith("`icub-drake evaluate (tiny)`")
    assert (out / "cleaned_vs_pass.png").read_bytes()[:4] == b"\x89PNG"
    info = json.loads((out / "campaign.json").read_text())
    assert info["arguments"]["passes"] == 1 and info["package_version"] and info["machine"]["cpu_count"] >= 1
    assert info["settings"]["conditions"]["blind"]["frames"]["wipe"] and info["runs"][0]["ran"] == 4
    assert not list(out.glob(".*"))
    # Rerun: everything is there, nothing runs, the rows stay as they are.
    before = (out / "episodes.csv").read_bytes()
    idle = InstantExecutor(lambda job: pytest.fail(f"{job} ran again"))
    again = run_campaign(tiny, out, progress=False, executor=idle)
    assert (again.skipped, again.ran, idle.jobs) == (4, 0, []) and (out / "episodes.csv").read_bytes() == before


def test_a_killed_campaign_resumes_with_only_the_remaining_episodes(tmp_path, tiny, campaign):
    out = tmp_path / "c"
    cmd = [sys.executable, "-m", "icub_drake.cli", "evaluate", "--task", "wipe", "--episodes", "2", "--conditions",
           "truth,blind", "--passes", "1", "--timing", "short", "--tpgmm", tiny.tpgmm, "--workers", "1",
           "--out", str(out)]
    # Its own session, signalled as a terminal's Ctrl-C signals the whole foreground group. SIGINT as a
    # terminal has it: a shell's background job (a CI runner's, say) starts with SIGINT ignored.
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 240
    while not ((out / "episodes.csv").is_file() and (out / "episodes.csv").read_text().count("\n") >= 2):
        assert proc.poll() is None and time.monotonic() < deadline, proc.stderr.read() if proc.poll() else "no row"
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    finished = (out / "episodes.csv").read_text()
    k = finished.count("\n") - 1
    assert 1 <= k < 4
    with open(out / "episodes.csv", "a") as f:
        f.write("wipe,blind,1,comp")  # and a write cut short, as a crash would leave it
    with pytest.warns(UserWarning, match="dropped a partial last line"):
        result = run_campaign(tiny, out, progress=False)
    assert (result.skipped, result.ran) == (k, 4 - k)
    assert (out / "episodes.csv").read_text().startswith(finished)
    resumed = {results.key(r): r for r in results.read_episodes(out / "episodes.csv", results.columns(1))}
    reference = {results.key(r): r for r in campaign[2]}
    assert resumed.keys() == reference.keys()
    assert all(same_figures(resumed[key], reference[key]) for key in reference)  # as if never interrupted
    runs = json.loads((out / "campaign.json").read_text())["runs"]
    assert len(runs) == 2 and all(r["machine"]["platform"] and "source" in r for r in runs)  # where each part ran


def test_a_terminated_campaign_stops_its_episode_processes(tmp_path, tiny):
    # `kill PID` (SIGTERM to the campaign alone, not its group) once left the episodes running, orphaned.
    out = tmp_path / "t"
    cmd = [sys.executable, "-m", "icub_drake.cli", "evaluate", "--task", "wipe", "--episodes", "2", "--conditions",
           "blind", "--passes", "1", "--timing", "short", "--tpgmm", tiny.tpgmm, "--workers", "2", "--out", str(out)]
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120

    def episodes():  # the campaign's episode processes (not multiprocessing's resource tracker)
        listing = subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True, text=True).stdout.split()
        return [int(p) for p in listing if "spawn_main" in Path(f"/proc/{p}/cmdline").read_text(errors="replace")]

    while len(children := episodes()) < 2:
        assert proc.poll() is None and time.monotonic() < deadline, proc.stderr.read() if proc.poll() else "no child"
        time.sleep(0.2)
    proc.terminate()
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    time.sleep(0.5)
    alive = []
    for pid in children:
        try:
            os.kill(pid, 0)
            alive.append(pid)
        except ProcessLookupError:
            pass
    assert not alive, f"episode processes {alive} outlived the campaign"
    assert (out / "summary.md").is_file()


def test_retry_failed_reruns_only_the_failed_episodes(tmp_path, tiny):
    config = dataclasses.replace(tiny, conditions=("truth",))
    flaky = InstantExecutor(lambda job: results.failed_row(*job.key, "RuntimeError: lost") if job.seed == 1 else
                            results.row_from_metrics(job.task, job.condition, job.seed, fake_metrics("wipe", [0.9])))
    run_campaign(config, tmp_path, progress=False, executor=flaky)
    kept = InstantExecutor(lambda job: pytest.fail("ran again"))
    assert run_campaign(config, tmp_path, progress=False, executor=kept).ran == 0
    fixed = InstantExecutor(lambda job: results.row_from_metrics(job.task, job.condition, job.seed,
                                                                 fake_metrics("wipe", [0.99])))
    retry = dataclasses.replace(config, retry_failed=True)
    assert run_campaign(retry, tmp_path, progress=False, executor=fixed).ran == 1
    rows = results.read_episodes(tmp_path / "episodes.csv", results.columns(1))
    assert [(r["seed"], r["status"], r["pass1"]) for r in rows] == [(0, "complete", 0.9), (1, "complete", 0.99)]
    # More episodes is a resume too: only the new seed runs.
    more = InstantExecutor(fixed.make_row)
    run_campaign(dataclasses.replace(config, episodes=3), tmp_path, progress=False, executor=more)
    assert [j.key for j in more.jobs] == [("wipe", "truth", 2)]


def test_a_campaign_killed_outright_has_its_run_closed_by_the_next_one(tmp_path, tiny):
    config = dataclasses.replace(tiny, conditions=("truth",), episodes=3)
    rows = InstantExecutor(lambda job: results.row_from_metrics(job.task, job.condition, job.seed,
                                                                fake_metrics("wipe", [0.9])))
    run_campaign(config, tmp_path, progress=False, executor=rows)
    # What a SIGKILL after the first episode leaves: its row and half the next, and a run that never ended.
    info = json.loads((tmp_path / "campaign.json").read_text())
    for key in ("ran", "interrupted", "finished"):
        del info["runs"][0][key]
    (tmp_path / "campaign.json").write_text(json.dumps(info))
    lines = (tmp_path / "episodes.csv").read_text().split("\n")
    (tmp_path / "episodes.csv").write_text("\n".join(lines[:2]) + "\n" + lines[2][:10])
    with pytest.warns(UserWarning, match="dropped a partial last line"):
        assert run_campaign(config, tmp_path, progress=False, executor=InstantExecutor(rows.make_row)).ran == 2
    killed, resumed = json.loads((tmp_path / "campaign.json").read_text())["runs"]
    assert killed | {"date": None, "machine": None, "source": None} == {
        "date": None, "command": "", "planned": 3, "skipped": 0, "episodes_before": 0, "machine": None, "source": None,
        "ran": 1, "interrupted": True, "killed": True, "finished": None}
    assert (resumed["episodes_before"], resumed["ran"], resumed["interrupted"]) == (1, 2, False) and resumed["finished"]
    assert "killed" not in resumed


# --- the command line ------------------------------------------------------------------------------------

def evaluate(tmp_path, *extra):
    return main(["evaluate", "--task", "wipe", "--episodes", "1", "--passes", "1", "--out", str(tmp_path / "c"),
                 *extra])


@pytest.mark.parametrize("extra, message", [
    (["--conditions", "truth,foo"], "--conditions gives truth,foo ('foo' is unknown); expected a comma-separated list"),
    (["--episodes", "0"], "--episodes 0; expected an integer >= 1"),
    (["--conditions", "paper"], "condition 'paper' needs the paper-architecture checkpoint: give --paper-ckpt PATH"),
    (["--conditions", "truth", "--tpgmm", "nowhere.npz"], "--tpgmm nowhere.npz: TP-GMM file not found"),
    (["--conditions", "truth,blind", "--passes", "auto"], "--passes auto looks again until the image shows a clean table"),
])
def test_bad_arguments_are_one_clean_line(tmp_path, capsys, extra, message):
    assert evaluate(tmp_path, *extra) == 2
    err = capsys.readouterr().err
    assert err.startswith("icub-drake evaluate: error:") and message in err and err.count("\n") == 1
    assert not (tmp_path / "c").exists()


def test_a_config_beyond_the_pass_or_seed_limits_is_refused_before_any_episode(tmp_path):
    from icub_drake.evaluate import CampaignError

    base = CampaignConfig(tasks=("wipe",), episodes=2, conditions=("truth",))
    for config, message in [(dataclasses.replace(base, passes=7), r"--passes 7; expected at most 6"),
                            (dataclasses.replace(base, seed_start=2**32 - 1), r"--seed-start 4294967295 with --episodes "
                                                                               r"2 runs seeds up to 4294967296")]:
        with pytest.raises(CampaignError, match=message):
            run_campaign(config, tmp_path / "c", progress=False)
        assert not (tmp_path / "c").exists()


def test_an_out_that_is_a_file_is_refused(tmp_path, capsys):
    (tmp_path / "c").write_text("mine")
    assert evaluate(tmp_path, "--conditions", "truth") == 2
    assert f"--out {tmp_path / 'c'} is a file; expected a campaign folder" in capsys.readouterr().err
    assert (tmp_path / "c").read_text() == "mine"


def test_a_tp_gmm_file_gmr_cannot_use_is_refused_before_any_episode(tmp_path, capsys):
    from icub_drake.simulate import DEFAULT_TPGMM

    with np.load(DEFAULT_TPGMM) as data:
        arrays = {k: data[k].copy() for k in data.files}
    arrays["sweep_priors"][0] = 0.0
    bad = tmp_path / "bad.npz"
    np.savez(bad, **arrays)
    assert evaluate(tmp_path, "--conditions", "truth", "--tpgmm", str(bad)) == 2
    err = capsys.readouterr().err
    assert f"--tpgmm: TP-GMM file {bad}: sweep_priors are [0.0," in err and err.count("\n") == 1
    assert not (tmp_path / "c").exists()


@pytest.mark.skipif(not DEFAULT_CHECKPOINT.is_file(), reason="the shipped estimator is not here")
def test_paper_refuses_a_checkpoint_of_another_architecture(tmp_path, capsys):
    assert evaluate(tmp_path, "--conditions", "paper", "--paper-ckpt", str(DEFAULT_CHECKPOINT)) == 2
    assert "holds arch 'default'; expected a checkpoint of arch 'paper'" in capsys.readouterr().err


def test_ray_without_ray_installed_names_the_extra(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` now raises ImportError
    assert evaluate(tmp_path, "--conditions", "truth", "--ray", "local") == 2
    assert "pip install 'icub-drake[ray]'" in capsys.readouterr().err


def test_a_rerun_with_other_settings_is_refused_and_changes_nothing(tmp_path, capsys, campaign, tiny):
    out = tmp_path / "c"
    shutil.copytree(campaign[0], out)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    code = main(["evaluate", "--task", "wipe", "--episodes", "2", "--conditions", "truth,blind", "--passes", "2",
                 "--timing", "short", "--tpgmm", tiny.tpgmm, "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and "holds a campaign made with other settings (passes: 1 in the campaign, 2 now)" in err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


# --- Ray -------------------------------------------------------------------------------------------------

def test_ray_runs_the_same_episodes_as_local_processes(tmp_path, tiny, campaign):
    pytest.importorskip("ray", reason="the optional Ray extra is not installed (pip install 'icub-drake[ray]')")
    config = dataclasses.replace(tiny, conditions=("truth",), ray="local", workers=2)
    result = run_campaign(config, tmp_path / "ray", progress=False)
    assert (result.ran, result.interrupted) == (2, False)
    rows = results.read_episodes(tmp_path / "ray" / "episodes.csv", results.columns(1))
    reference = {results.key(r): r for r in campaign[2]}
    assert all(r["status"] == "complete" and same_figures(r, reference[results.key(r)]) for r in rows)


def test_summarise_rewrites_a_folders_summary_from_its_episodes(tmp_path, capsys):
    out = tmp_path / "campaign"
    out.mkdir()
    cols = results.columns(3)
    for row in synthetic_rows():
        results.append_row(out / "episodes.csv", row, cols)
    (out / "campaign.json").write_text(json.dumps({"settings": {"passes": 3}, "command": "icub-drake evaluate …",
                                                   "created": "2026-12-01T00:00:00", "updated": "2026-12-02T00:00:00"}))
    before = (out / "episodes.csv").read_bytes()
    assert main(["summarise", str(out)]) == 0
    md = (out / "summary.md").read_text()
    assert md.startswith("`icub-drake evaluate …`") and "run 2026-12-01 to 2026-12-02" in md
    assert "bootstrap interval" in md and json.loads((out / "summary.json").read_text())["episodes"] == 12
    assert (out / "cleaned_vs_pass.png").is_file() and (out / "episodes.csv").read_bytes() == before
    (out / "campaign.json").write_text("{}")
    assert main(["summarise", str(out)]) == 2
    assert "not a campaign record" in capsys.readouterr().err
    assert main(["summarise", str(tmp_path / "none")]) == 2
    assert "campaign.json: not found" in capsys.readouterr().err
    auto = tmp_path / "auto"  # a --passes auto campaign's rows hold the most passes an episode may make
    auto.mkdir()
    for row in synthetic_rows():
        results.append_row(auto / "episodes.csv", row, results.columns(6))
    (auto / "campaign.json").write_text(json.dumps({"settings": {"passes": "auto"}, "command": "icub-drake evaluate …"}))
    assert main(["summarise", str(auto)]) == 0 and "cleaned after pass 6" in (auto / "summary.md").read_text()


@pytest.mark.slow
def test_sigterm_stops_a_campaign_with_its_rows_kept_and_a_rerun_finishes_it(tmp_path, quick_tpgmm):
    out = tmp_path / "c"
    argv = [sys.executable, "-m", "icub_drake", "evaluate", "--task", "wipe", "--episodes", "4", "--conditions", "truth",
            "--passes", "1", "--timing", "short", "--tpgmm", str(quick_tpgmm), "--workers", "1", "--out", str(out)]
    env = os.environ | {"PYTHONWARNINGS": "ignore"}
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and proc.poll() is None:
        csv = out / "episodes.csv"
        if csv.exists() and len(csv.read_text().splitlines()) >= 2:  # the header and one episode
            break
        time.sleep(0.2)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=300) == 130
    kept = results.read_episodes(out / "episodes.csv", results.columns(1))
    assert 1 <= len(kept) < 4 and (out / "campaign.json").exists()
    done = subprocess.run(argv, capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    assert f"{4 - len(kept)} episodes ran, {len(kept)} of 4 were already in" in done.stdout
    rows = results.read_episodes(out / "episodes.csv", results.columns(1))
    assert sorted(r["seed"] for r in rows) == [0, 1, 2, 3]


def test_a_campaign_from_before_the_episode_task_does_not_resume_with_it(tmp_path):
    from icub_drake.evaluate import FORMAT, CampaignError, _previous_campaign

    cnn = {"path": "net.safetensors", "sha256": "ab"}
    (tmp_path / "campaign.json").write_text(json.dumps({"format": FORMAT, "settings": {"conditions": {"cnn": cnn}}}))
    with pytest.raises(CampaignError, match="conditions.cnn.task"):
        _previous_campaign(tmp_path, {"conditions": {"cnn": {**cnn, "task": "episode"}}})
    assert _previous_campaign(tmp_path, {"conditions": {"cnn": {**cnn, "task": "per look"}}})


def test_a_campaign_from_before_the_canonical_view_resumes_only_with_the_camera_view(tmp_path):
    from icub_drake.evaluate import FORMAT, CampaignError, _previous_campaign

    cnn = {"path": "net.safetensors", "sha256": "ab", "task": "episode"}
    (tmp_path / "campaign.json").write_text(json.dumps({"format": FORMAT, "settings": {"conditions": {"cnn": cnn}}}))
    with pytest.raises(CampaignError, match='conditions.cnn.view: "camera" in the campaign, "canonical" now'):
        _previous_campaign(tmp_path, {"conditions": {"cnn": {**cnn, "view": "canonical"}}})
    assert _previous_campaign(tmp_path, {"conditions": {"cnn": {**cnn, "view": "camera"}}})


def test_the_csv_is_read_with_its_own_header_when_asked(tmp_path):
    path = tmp_path / "episodes.csv"
    results.append_row(path, {"task": "wipe", "condition": "cnn", "seed": 1, "status": "complete", "error": "",
                              "pass1": 0.5, "pass6": 0.9}, results.columns(6))
    (row,) = results.read_episodes(path, None)
    assert row["pass6"] == 0.9 and row["pass4"] is None
    with pytest.raises(results.ResultsError, match="expected"):
        results.read_episodes(path, results.columns(3))


# --- appearance -----------------------------------------------------------------------------------------

def test_a_campaign_with_random_appearance_draws_each_episodes_scene_and_refuses_a_plain_rerun(tmp_path, tiny, capsys):
    out = tmp_path / "a"
    config = dataclasses.replace(tiny, conditions=("truth",), episodes=1, appearance="texture,light")
    result = run_campaign(config, out, progress=False)
    assert (result.ran, result.interrupted) == (1, False)
    assert json.loads((out / "campaign.json").read_text())["settings"]["appearance"] == "texture,light"
    (row,) = results.read_episodes(out / "episodes.csv", results.columns(1))
    assert row["status"] == "complete"
    code = main(["evaluate", "--task", "wipe", "--episodes", "1", "--conditions", "truth", "--passes", "1",
                 "--timing", "short", "--tpgmm", tiny.tpgmm, "--out", str(out)])
    assert code == 2 and "appearance" in capsys.readouterr().err
    assert main(["evaluate", "--task", "wipe", "--episodes", "1", "--conditions", "truth", "--appearance", "sky",
                 "--out", str(tmp_path / "b")]) == 2
    assert "--appearance 'sky': expected families among" in capsys.readouterr().err


def test_the_campaign_figure_takes_each_condition_from_one_folder_and_names_a_clash(tmp_path):
    import importlib.util

    from icub_drake.config import REPO_ROOT

    spec = importlib.util.spec_from_file_location("figure", REPO_ROOT / "docs" / "figures" / "make_campaign_figure.py")
    figure = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(figure)
    a, b = tmp_path / "a", tmp_path / "b"
    for folder in (a, b):
        folder.mkdir()
        for row in synthetic_rows():
            results.append_row(folder / "episodes.csv", row, results.columns(3))
    with pytest.raises(SystemExit, match="sweep / blind is in both .* and .*b; expected each task and condition in one folder"):
        figure.campaign_rows([str(a), str(b)])
    with pytest.raises(SystemExit, match="no cnn episodes in"):
        figure.campaign_rows([f"{a}:cnn"])
    rows = figure.campaign_rows([f"{a}:truth", f"{b}:blind"])
    assert {(r["task"], r["condition"]) for r in rows} == {("wipe", "truth"), ("sweep", "blind")} and len(rows) == 12
    out = tmp_path / "fig.png"
    assert figure.main([f"{a}:truth", f"{b}:blind", "--out", str(out)]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG" and not list(tmp_path.glob(".fig.png.*"))


def test_the_view_a_network_reads_is_a_setting_of_the_campaign_and_goes_to_every_episode(capsys):
    import argparse

    from icub_drake.commands.evaluate import add_arguments, command_line
    from icub_drake.evaluate import campaign_settings, plan_jobs

    parser = argparse.ArgumentParser()
    add_arguments(parser)
    args = parser.parse_args(["--task", "sweep", "--episodes", "2", "--conditions", "cnn,truth", "--view", "camera",
                              "--out", "c"])
    assert "--view camera" in command_line(args)
    assert "--view" not in command_line(parser.parse_args(["--task", "sweep", "--episodes", "2", "--out", "c"]))
    config = CampaignConfig(tasks=("sweep",), episodes=2, conditions=("cnn", "truth"), view="camera")
    settings = campaign_settings(config, -0.03, "name: default\n")
    assert settings["conditions"]["cnn"]["view"] == "camera" and "view" not in settings["conditions"]["truth"]
    assert {job.view for job in plan_jobs(config, settings)} == {"camera"}
    with pytest.raises(SystemExit):
        parser.parse_args(["--task", "wipe", "--episodes", "1", "--view", "eye", "--out", "c"])
    assert "--view: invalid choice: 'eye'" in capsys.readouterr().err

"""Episode campaigns: N seeded episodes per task under several conditions, streamed to CSV, summarised.

``run_campaign(config, out)`` writes into the folder `out`:

- ``campaign.json`` — the settings results depend on (passes, timing, scenario, model files' sha256, each
  condition's settings), the resolved arguments of the last run, package version, git commit, machine,
  dates, and one entry per run. Written before the first episode, with ``scenario.yaml`` (resolved).
- ``episodes.csv`` — one row per finished episode (`campaign.results`), appended as each finishes.
- ``summary.json``, ``summary.md``, ``cleaned_vs_pass.png`` — `campaign.summary` over every row.

Episode e of task T runs with seed ``seed_start + e`` for its dirt and its estimator, the same for every
condition: conditions are compared on the same tables. Rerunning into the same folder resumes: an
episode already in ``episodes.csv`` — complete, diverged or failed — is not run again (``retry_failed``
reruns the failed ones: a timeout or a lost worker may not recur; a divergence is deterministic and is
kept). Adding tasks, conditions or episodes to a campaign is a resume too; changing what the existing
rows depend on (passes, timing, scenario, a model file's content) is refused with the differences named.
"""

from __future__ import annotations

import datetime
import hashlib
import json
import os
import platform
import warnings
from dataclasses import asdict, dataclass, field
from pathlib import Path

import icub_drake
from icub_drake.campaign import results, summary
from icub_drake.campaign.episode import BLIND_PLANS, BLIND_SEED, CONDITIONS, TIMINGS, EpisodeJob, timing_dict
from icub_drake.campaign.seeds import SEED_MAX, SEED_RANGE
from icub_drake.config import DATA_ROOT, DEFAULT_CHECKPOINT, DEFAULT_TPGMM, REPO_ROOT  # noqa: F401 (re-exported)
from icub_drake.io import sha256_file, write_atomic
from icub_drake.signals import interrupts_as_keyboard_interrupt
from icub_drake.tasks import MAX_PASSES, TASKS

FORMAT = "icub_drake.evaluate/1"


class CampaignError(ValueError):
    """A campaign that cannot run as asked (bad arguments, a conflicting resume), with the reason."""


@dataclass(frozen=True)
class CampaignConfig:
    """What to run. tasks ⊆ {wipe, sweep}; conditions ⊆ `CONDITIONS`; seeds seed_start … seed_start +
    episodes − 1; ray: None (local processes), a Ray address, or ``local``."""

    tasks: tuple[str, ...]
    episodes: int
    conditions: tuple[str, ...] = ("cnn", "truth", "blind")
    seed_start: int = 0
    passes: int | str = 3  # or "auto": until the eye sees a clean table, at most simulate.MAX_AUTO_PASSES
    workers: int = 1
    ray: str | None = None
    checkpoint: str | None = None  # None: the shipped network for the scenario (config.default_checkpoint)
    paper_checkpoint: str | None = None
    tpgmm: str = str(DEFAULT_TPGMM)
    scenario: str = "default"
    timing: str = "default"
    episode_timeout: float = 900.0
    retry_failed: bool = False
    task_per_look: bool = False  # a network's task from each look alone (default: from the episode's looks)
    appearance: str = "plain"  # or "random" / families: each episode's scene drawn from its seed (appearance.episode_scene)
    view: str = "canonical"  # or "camera": what a network reads (estimators.make_estimator)

    def __post_init__(self):
        if self.checkpoint is None:  # the shipped network for the scenario: the whole table's where both arms work
            from icub_drake.config import default_checkpoint, load_scenario

            object.__setattr__(self, "checkpoint", str(default_checkpoint(load_scenario(self.scenario))))


@dataclass
class CampaignResult:
    """planned: this run's episodes; skipped: already in episodes.csv; ran: rows written by this run."""

    planned: int
    skipped: int
    ran: int = 0
    interrupted: bool = False
    summaries: list[dict] = field(default_factory=list)


def validate(config: CampaignConfig) -> None:
    """CampaignError naming the first bad argument (by its command-line flag)."""
    bad_tasks = [t for t in config.tasks if t not in TASKS]
    if not config.tasks or bad_tasks or len(set(config.tasks)) != len(config.tasks):
        raise CampaignError(f"--task gives {list(config.tasks)}; expected wipe, sweep or both, once each")
    unknown = [c for c in config.conditions if c not in CONDITIONS]
    if unknown or not config.conditions or len(set(config.conditions)) != len(config.conditions):
        raise CampaignError(f"--conditions gives {','.join(config.conditions) or 'nothing'}"
                            f"{f' ({unknown[0]!r} is unknown)' if unknown else ''}; expected a comma-separated "
                            f"list of distinct conditions from {','.join(CONDITIONS)}")
    checks = [("--episodes", config.episodes, 1), ("--workers", config.workers, 1), ("--seed-start", config.seed_start, 0)]
    if config.passes != "auto":
        checks.append(("--passes", config.passes, 1))
    for flag, value, least in checks:
        if isinstance(value, bool) or not isinstance(value, int) or value < least:
            raise CampaignError(f"{flag} {value!r}; expected an integer >= {least}")
    if config.passes != "auto" and config.passes > MAX_PASSES:
        raise CampaignError(f"--passes {config.passes!r}; expected at most {MAX_PASSES} (or auto)")
    if config.seed_start + config.episodes - 1 > SEED_MAX:
        raise CampaignError(f"--seed-start {config.seed_start} with --episodes {config.episodes} runs seeds up to "
                            f"{config.seed_start + config.episodes - 1}; expected seeds in {SEED_RANGE}")
    if config.passes == "auto" and "blind" in config.conditions:
        raise CampaignError("--passes auto looks again until the image shows a clean table; the blind condition "
                            "never looks at the image: give --passes N for it")
    if config.timing not in TIMINGS:
        raise CampaignError(f"--timing {config.timing!r}; expected one of {sorted(TIMINGS)}")
    if not config.episode_timeout > 0:
        raise CampaignError(f"--episode-timeout {config.episode_timeout!r}; expected a positive number of seconds")
    if "paper" in config.conditions and not config.paper_checkpoint:
        raise CampaignError("condition 'paper' needs the paper-architecture checkpoint: give --paper-ckpt PATH "
                            "(written by `icub-drake train --arch paper`)")
    if not Path(config.tpgmm).is_file():
        raise CampaignError(f"--tpgmm {config.tpgmm}: TP-GMM file not found")
    from icub_drake.learning.model_io import load_tp_gmms

    try:  # here, not in every episode: a bad file would otherwise turn each into a failed row
        load_tp_gmms(config.tpgmm)
    except ValueError as exc:
        raise CampaignError(f"--tpgmm: {exc}") from None
    if "cnn" in config.conditions:
        _check_checkpoint("--ckpt", config.checkpoint, None)
    if "paper" in config.conditions:
        _check_checkpoint("--paper-ckpt", config.paper_checkpoint, "paper")
    if config.ray is not None:
        from icub_drake.campaign.executors import import_ray

        try:
            import_ray()
        except ImportError as exc:
            raise CampaignError(str(exc)) from None


def _check_checkpoint(flag: str, path: str, arch: str | None) -> None:
    from icub_drake.perception.checkpoint import read_metadata

    if not Path(path).is_file():
        raise CampaignError(f"{flag} {path}: checkpoint not found")
    try:
        found = read_metadata(path)["arch"]
    except ValueError as exc:
        raise CampaignError(f"{flag} {path}: {exc}") from None
    if arch is not None and found != arch:
        raise CampaignError(f"{flag} {path} holds arch {found!r}; expected a checkpoint of arch {arch!r}")


def campaign_settings(config: CampaignConfig, table_z: float, scenario_yaml: str) -> dict:
    """What this run's rows depend on (compared with an existing campaign's: see `conflicts`)."""
    from icub_drake.campaign.episode import blind_frames

    conditions: dict[str, dict] = {}
    for c in config.conditions:
        if c in ("cnn", "paper"):
            path = config.checkpoint if c == "cnn" else config.paper_checkpoint
            conditions[c] = {"path": str(path), "sha256": sha256_file(path),
                             "task": "per look" if config.task_per_look else "episode", "view": config.view}
        elif c == "blind":
            conditions[c] = {"source": "mean frames of teacher plans, centred on the workspace", "plans": BLIND_PLANS,
                             "seed": BLIND_SEED,
                             "frames": {t: blind_frames(t, table_z).round(9).tolist() for t in config.tasks}}
        else:
            conditions[c] = {}
    settings = {"passes": config.passes, "timing": {"name": config.timing, **timing_dict(config.timing)},
                "scenario": {"name": config.scenario, "sha256": hashlib.sha256(scenario_yaml.encode()).hexdigest()},
                "tpgmm": {"path": str(config.tpgmm), "sha256": sha256_file(config.tpgmm)}, "conditions": conditions,
                "appearance": config.appearance}
    if "sweep" in config.tasks:  # a seed's lentils depend on the layouts the sampler draws from
        from icub_drake.dirt.sampling import LENTIL_LAYOUTS

        settings["dirt"] = {"lentil_layouts": dict(LENTIL_LAYOUTS)}
    return settings


def column_passes(passes) -> int:
    """The passes a campaign's rows hold: `passes`, or for "auto" the most an episode makes (an episode
    that found the table clean earlier keeps its last value: a clean table stays clean)."""
    from icub_drake.simulate import MAX_AUTO_PASSES

    return MAX_AUTO_PASSES if passes == "auto" else passes


def conflicts(old, new, where: str = "") -> list[str]:
    """Where `new` settings contradict `old` (keys in only one of them are additions, not conflicts;
    ``path`` entries are informational: a moved file with the same sha256 is the same file)."""
    if isinstance(old, dict) and isinstance(new, dict):
        return [d for k in old.keys() & new.keys() if k != "path"
                for d in conflicts(old[k], new[k], f"{where}.{k}" if where else k)]
    if old != new:
        return [f"{where}: {json.dumps(old)} in the campaign, {json.dumps(new)} now"]
    return []


def _merge(old: dict, new: dict) -> dict:
    out = dict(old)
    for k, v in new.items():
        out[k] = _merge(old[k], v) if isinstance(v, dict) and isinstance(old.get(k), dict) else v
    return out


def plan_jobs(config: CampaignConfig, settings: dict) -> list[EpisodeJob]:
    """Every episode of the campaign, by task, then seed, then condition (a campaign cut short holds all
    conditions of its first seeds: paired comparisons)."""
    jobs = []
    for task in config.tasks:
        for seed in range(config.seed_start, config.seed_start + config.episodes):
            for c in config.conditions:
                checkpoint = {"cnn": config.checkpoint, "paper": config.paper_checkpoint}.get(c)
                frames = settings["conditions"]["blind"]["frames"][task] if c == "blind" else None
                jobs.append(EpisodeJob(task, c, seed, config.passes, str(config.tpgmm), config.scenario,
                                       config.timing, None if checkpoint is None else str(checkpoint),
                                       None if frames is None else tuple(map(tuple, frames)), config.task_per_look,
                                       config.appearance, config.view))
    return jobs


def _machine() -> dict:
    return {"platform": platform.platform(), "machine": platform.machine(), "python": platform.python_version(),
            "cpu_count": os.cpu_count()}


def _source() -> dict:
    """The git commit of the code that ran, and whether the tree had changes (informational); an installed
    package's version instead (its folder is not a checkout, though it may lie inside someone's)."""
    import subprocess

    if DATA_ROOT != REPO_ROOT:
        from icub_drake import __version__

        return {"package_version": __version__}

    try:
        def git(*cmd):
            return subprocess.run(["git", *cmd], cwd=REPO_ROOT, capture_output=True, text=True, timeout=10,
                                  check=True).stdout.strip()

        dirty = bool(git("status", "--porcelain", "--untracked-files=no"))
        return {"git_commit": git("rev-parse", "HEAD"), "dirty": dirty}
    except (OSError, subprocess.SubprocessError):
        return {}


def _now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def _describe(row: dict, passes: int) -> str:
    last = row.get(f"pass{passes}")
    tail = f"{last:.0%}" if isinstance(last, float) else row["error"][:40]
    return f"{row['task']}/{row['condition']}/seed {row['seed']}: {row['status']} {tail}"


def write_summary(out: Path, rows: list[dict], passes: int, command: str, note: str | None = None) -> list[dict]:
    """summary.json, summary.md and cleaned_vs_pass.png of `rows` into `out`; returns the summaries.
    `note` (under the command in summary.md) defaults to the episode count, version, date and machine."""
    summaries = summary.summarise(rows, passes)
    if note is None:
        note = (f"{len(rows)} episodes; icub_drake {icub_drake.__version__}, {datetime.date.today()}, "
                f"{platform.machine()}, {os.cpu_count()} cores.")
    write_atomic(out / "summary.json", json.dumps({"command": command, "passes": passes, "created": _now(),
                                                   "episodes": len(rows), "groups": summaries}, indent=1))
    write_atomic(out / "summary.md", summary.summary_markdown(summaries, passes, command, note))
    write_atomic(out / "cleaned_vs_pass.png", summary.cleaned_vs_pass_png(rows, passes))
    return summaries


def _ray_tasks(config: CampaignConfig):
    from icub_drake.campaign.executors import RayTasks

    try:
        return RayTasks(config.ray, config.workers)
    except (ConnectionError, RuntimeError, ValueError) as exc:
        raise CampaignError(f"--ray {config.ray}: could not start or reach Ray ({type(exc).__name__}: {exc})") from None


def _previous_campaign(out: Path, settings: dict) -> dict | None:
    """The folder's campaign.json (None for a new folder); CampaignError if its settings conflict."""
    json_path = out / "campaign.json"
    if not json_path.is_file():
        if (out / "episodes.csv").exists():
            raise CampaignError(f"{out} has an episodes.csv but no campaign.json; expected a folder made by "
                                f"`icub-drake evaluate` (or a new one)")
        return None
    previous = json.loads(json_path.read_text())
    for network in ("cnn", "paper"):  # campaigns from before the keys read each look's task alone, and the
        recorded = previous.get("settings", {}).get("conditions", {}).get(network)  # camera's image as it is
        if isinstance(recorded, dict) and "path" in recorded:
            recorded.setdefault("task", "per look")
            recorded.setdefault("view", "camera")
    if "settings" in previous:  # campaigns from before the key showed the scenario's own look
        previous["settings"].setdefault("appearance", "plain")
    found = conflicts(previous.get("settings", {}), settings)
    if previous.get("format") != FORMAT or found:
        why = "; ".join(found) or f"format {previous.get('format')!r}, expected {FORMAT!r}"
        raise CampaignError(f"{out} holds a campaign made with other settings ({why}); rerun with the same "
                            f"settings to resume it, or give another --out")
    return previous


def _finished(csv_path: Path, cols: tuple[str, ...], retry_failed: bool) -> tuple[set[tuple[str, str, int]], int]:
    """(task, condition, seed) of the episodes already in the CSV, after dropping a partial last line and,
    with `retry_failed`, the failed rows (rewritten without them); and the rows found before that rewrite."""
    if results.repair(csv_path):
        warnings.warn(f"{csv_path}: dropped a partial last line (a write cut short); that episode runs again")
    rows = results.read_episodes(csv_path, cols)
    found = len(rows)
    if retry_failed and any(r["status"] == "failed" for r in rows):
        rows = [r for r in rows if r["status"] != "failed"]
        results.rewrite(csv_path, rows, cols)
    return {results.key(r) for r in rows}, found


def _close_killed_runs(runs: list[dict], rows: int) -> list[dict]:
    """`runs` (campaign.json's) with each entry that never recorded its end closed: its process was killed
    outright (SIGKILL, a power cut), which no handler sees. Marked interrupted and killed, ``finished`` null
    (unknown); ``ran`` is what episodes.csv tells, the rows it added (from its ``episodes_before`` to the
    next run's, or to the `rows` found now), None for an entry from before runs recorded it."""
    closed = [dict(run) for run in runs]
    for k, run in enumerate(closed):
        if "finished" in run:
            continue
        after = closed[k + 1].get("episodes_before") if k + 1 < len(closed) else rows
        ran = after - run["episodes_before"] if after is not None and "episodes_before" in run else None
        run |= {"ran": ran, "interrupted": True, "killed": True, "finished": None}
    return closed


def run_campaign(config: CampaignConfig, out, *, command: str = "", progress: bool = True,
                 executor=None) -> CampaignResult:
    """Run (or resume) the campaign into the folder `out`; see the module docstring. Ctrl-C stops it with
    every finished episode in episodes.csv and the summary written (result.interrupted). `executor`
    (tests): an `Executor` to use instead of the one `config` names."""
    import yaml
    from tqdm import tqdm

    from icub_drake.campaign.executors import LocalProcesses, run_jobs
    from icub_drake.config import load_scenario, scenario_to_dict

    validate(config)
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise CampaignError(f"--out {out} is a file; expected a campaign folder")
    csv_path, json_path = out / "episodes.csv", out / "campaign.json"
    scenario = load_scenario(config.scenario)
    scenario_yaml = yaml.safe_dump(scenario_to_dict(scenario), sort_keys=False)
    settings = campaign_settings(config, scenario.table.xyz[2], scenario_yaml)
    previous = _previous_campaign(out, settings)
    cols = results.columns(column_passes(config.passes), both_arms=scenario.both_arms)
    done, found = _finished(csv_path, cols, config.retry_failed)
    planned = plan_jobs(config, settings)
    jobs = [j for j in planned if j.key not in done]
    result = CampaignResult(planned=len(planned), skipped=len(planned) - len(jobs))
    record = {"settings": _merge(previous["settings"], settings) if previous else settings,
              "arguments": asdict(config), "command": command, "package_version": icub_drake.__version__,
              "machine": _machine(), "source": _source(), "created": previous["created"] if previous else _now(),
              "updated": _now()}
    # Each run keeps its own machine and commit: a resumed campaign may be finished elsewhere, and a sweep's
    # episodes do not repeat exactly on another CPU (README, "One sweep episode is one draw").
    runs = [*_close_killed_runs((previous or {}).get("runs", []), found),
            {"date": _now(), "command": command, "planned": result.planned, "skipped": result.skipped,
             "episodes_before": len(done), "machine": record["machine"], "source": record["source"]}]
    write_atomic(json_path, json.dumps({"format": FORMAT, **record, "runs": runs}, indent=1))
    write_atomic(out / "scenario.yaml", scenario_yaml)

    bar = tqdm(total=len(jobs), unit="episode", disable=not progress, dynamic_ncols=True)

    def on_row(job: EpisodeJob, row: dict) -> None:
        if row["status"] == "interrupted":  # did not finish: it will run again
            return
        results.append_row(csv_path, row, cols)
        result.ran += 1
        bar.update(1)
        bar.set_postfix_str(_describe(row, column_passes(config.passes)))

    # `kill` (SIGTERM) stops a campaign as Ctrl-C does: by default it would end this process at once and
    # leave its episode processes running, orphaned, to the end of their episodes.
    try:
        with interrupts_as_keyboard_interrupt():
            if jobs:
                if executor is None:
                    executor = _ray_tasks(config) if config.ray else LocalProcesses(config.workers)
                run_jobs(jobs, executor, on_row, config.episode_timeout)
    except KeyboardInterrupt:
        result.interrupted = True
    finally:
        bar.close()
    result.summaries = write_summary(out, results.read_episodes(csv_path, cols), column_passes(config.passes), command)
    runs[-1] |= {"ran": result.ran, "interrupted": result.interrupted, "finished": _now()}
    write_atomic(json_path, json.dumps({"format": FORMAT, **record, "runs": runs}, indent=1))
    return result

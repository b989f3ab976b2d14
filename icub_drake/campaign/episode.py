"""One campaign episode, as a worker runs it: (task, condition, seed) -> a row of ``episodes.csv``.

Conditions (`CONDITIONS`), all on the same dirt for a given seed (``episode_dirt(task, seed=seed, arms=...)``:
the right arm's workspace, or the whole table where both arms work):

- ``cnn`` — the shipped estimator (``models/estimator/default.safetensors``, or ``--ckpt``) reads the image.
- ``paper`` — the paper's two-AlexNet configuration (a checkpoint of arch ``paper``, ``--paper-ckpt``).
- ``truth`` — the frames the scripted teacher would choose for the remaining dirt (`TruthEstimator`,
  seeded with the episode's seed): perception taken out, control left.
- ``blind`` — `BlindEstimator`: ignores the image; the true task, and always the same frames, the mean
  of the task's training frames moved to the workspace centre (`blind_frames`).

`run_episode` never raises for a failing episode: an exception becomes a ``failed`` row.
"""

from __future__ import annotations

import dataclasses
import time
import warnings
from dataclasses import dataclass

# The estimators live in icub_drake.estimators; campaigns and their tests name them from here too.
from icub_drake.estimators import (  # noqa: F401
    BLIND_PLANS,
    BLIND_SEED,
    CONDITIONS,
    BlindEstimator,
    blind_frames,
    centred,
    make_estimator,
    mean_frames,
)
from icub_drake.robot.pass_plan import PassTiming

from .results import failed_row, row_from_metrics

# "short": a 5.7 s pass (tests/episode/test_simulate.py's), for smoke runs and tests; its figures are not
# comparable with the default timing's.
TIMINGS = {"default": PassTiming(),
           "short": PassTiming(look=0.2, approach=1.5, descend=0.6, lift=0.4, ret=1.0, max_path=2.0)}


@dataclass(frozen=True)
class EpisodeJob:
    """Everything a worker needs for one episode (picklable: sent to spawned processes and Ray tasks).

    checkpoint: the estimator file for ``cnn`` / ``paper`` (else None); blind_frames: (3, 3) rows
    (x, y, θ) for ``blind`` (else None), computed once by the parent; task_per_look, view: see `make_estimator`."""

    task: str
    condition: str
    seed: int
    passes: int | str  # or "auto"
    tpgmm: str
    scenario: str = "default"
    timing: str = "default"
    checkpoint: str | None = None
    blind_frames: tuple[tuple[float, float, float], ...] | None = None
    task_per_look: bool = False
    appearance: str = "plain"  # see appearance.episode_scene
    view: str = "canonical"

    @property
    def key(self) -> tuple[str, str, int]:
        return self.task, self.condition, self.seed


def run_episode(job: EpisodeJob) -> dict:
    """Simulate the job's episode (no video, replay or run folder) and return its row; any exception
    becomes a ``failed`` row naming it. An ``interrupted`` episode's row keeps that status (the caller
    drops it: the episode is to run again)."""
    warnings.simplefilter("ignore")  # workers share the terminal with the progress bar
    start = time.perf_counter()
    try:
        from icub_drake.config import load_scenario
        from icub_drake.dirt.sampling import episode_dirt
        from icub_drake.simulate import load_models, simulate_episode

        from icub_drake.appearance import episode_scene

        scenario = episode_scene(load_scenario(job.scenario), job.appearance, job.seed)
        estimator, uses_dirt = make_estimator(job.condition, job.task, scenario, job.seed, job.checkpoint,
                                              fixed_frames=job.blind_frames, task_per_look=job.task_per_look, view=job.view)
        spec = episode_dirt(job.task, None, job.seed, arms=scenario.arms)
        # The blind baseline cleans every pass: it must not see the image, not even to tell that it is clean.
        metrics = simulate_episode(scenario, spec, estimator, uses_dirt, load_models(job.tpgmm), passes=job.passes,
                                   seed=job.seed, progress=False, video=False, replay=False,
                                   timing=TIMINGS[job.timing], skip_clean=job.condition != "blind")
    except Exception as exc:  # noqa: BLE001 - a failed episode is a row, never lost
        return failed_row(job.task, job.condition, job.seed, f"{type(exc).__name__}: {exc}",
                          round(time.perf_counter() - start, 3))
    if job.passes == "auto" and metrics["status"] == "complete":
        # Every row holds pass1 ... pass6: an episode that stopped on a clean table stays as it ended.
        from icub_drake.simulate import MAX_AUTO_PASSES

        metrics["passes"] += [metrics["passes"][-1]] * (MAX_AUTO_PASSES - len(metrics["passes"]))
    row = row_from_metrics(job.task, job.condition, job.seed, metrics)
    if "placement" in spec.meta:
        row["placement"] = spec.meta["placement"]
    return row


def timing_dict(name: str) -> dict:
    """The PassTiming of a `TIMINGS` name as a plain dict (for campaign.json). Its `turns` is left out: the
    episode sets it from the scenario's arms, which campaign.json records as the scenario."""
    timing = dataclasses.asdict(TIMINGS[name])
    del timing["turns"]
    return timing

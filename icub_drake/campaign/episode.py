"""One campaign episode, as a worker runs it: (task, condition, seed) -> a row of ``episodes.csv``.

Conditions (`CONDITIONS`), all on the same dirt for a given seed (``sample_dirt(default_rng(seed), task)``):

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

import numpy as np

from icub_drake.robot.pass_plan import PassTiming

from .results import failed_row, row_from_metrics

CONDITIONS = ("cnn", "truth", "blind", "paper")
# "short": a 5.7 s pass (tests/episode/test_simulate.py's), for smoke runs and tests; its figures are not
# comparable with the default timing's.
TIMINGS = {"default": PassTiming(),
           "short": PassTiming(look=0.2, approach=1.5, descend=0.6, lift=0.4, ret=1.0, max_path=2.0)}
# The blind frames: the mean over this many teacher plans per task, drawn from this seed.
BLIND_PLANS = 100
BLIND_SEED = 0


@dataclass(frozen=True)
class EpisodeJob:
    """Everything a worker needs for one episode (picklable: sent to spawned processes and Ray tasks).

    checkpoint: the estimator file for ``cnn`` / ``paper`` (else None); blind_frames: (3, 3) rows
    (x, y, θ) for ``blind`` (else None), computed once by the parent."""

    task: str
    condition: str
    seed: int
    passes: int | str  # or "auto"
    tpgmm: str
    scenario: str = "default"
    timing: str = "default"
    checkpoint: str | None = None
    blind_frames: tuple[tuple[float, float, float], ...] | None = None

    @property
    def key(self) -> tuple[str, str, int]:
        return self.task, self.condition, self.seed


class BlindEstimator:
    """FrameEstimator callable (image, dirt) → (task, frames (3, 3)) that looks at neither: the true task
    and fixed frames. A lower bound for perception: what knowing only the task is worth."""

    def __init__(self, task: str, frames):
        frames = np.asarray(frames, float)
        if frames.shape != (3, 3) or not np.isfinite(frames).all():
            raise ValueError(f"blind frames have shape {frames.shape} (finite: {np.isfinite(frames).all()}); "
                             f"expected finite (3, 3) rows (x, y, θ)")
        self.task, self.frames = task, frames

    def __call__(self, rgb: np.ndarray, dirt=None) -> tuple[str, np.ndarray]:
        return self.task, self.frames.copy()


def mean_frames(poses: np.ndarray) -> np.ndarray:
    """poses (n_demos, 3, 3) rows (x, y, θ) -> (3, 3): per frame the mean position and the circular mean
    heading (a sweep's final heading is ±π: an arithmetic mean of those would point the wrong way)."""
    poses = np.asarray(poses, float)
    if poses.ndim != 3 or poses.shape[1:] != (3, 3) or len(poses) == 0:
        raise ValueError(f"poses have shape {poses.shape}; expected (n_demos >= 1, 3, 3)")
    heading = np.arctan2(np.sin(poses[:, :, 2]).mean(0), np.cos(poses[:, :, 2]).mean(0))
    return np.column_stack([poses[:, :, :2].mean(0), heading])


def centred(frames: np.ndarray, center: np.ndarray) -> np.ndarray:
    """frames (3, 3) translated so that the three positions' centroid is `center` (2,); headings kept."""
    frames = np.array(frames, float)
    frames[:, :2] += np.asarray(center, float) - frames[:, :2].mean(0)
    return frames


def blind_frames(task: str, table_z: float, n_plans: int = BLIND_PLANS, seed: int = BLIND_SEED) -> np.ndarray:
    """The ``blind`` condition's frames (3, 3): the mean (`mean_frames`) of the frames of `n_plans` teacher
    plans for dirt sampled as the dataset's, centred on `WORKSPACE.center`.

    From teacher plans rather than the TP-GMM file (which keeps only the fitted Gaussians and the demo
    indices, not the frames) or the dataset (git-ignored, not on every machine): the demonstrations the
    TP-GMMs were fitted on are this teacher's plans for this dirt sampler, so the mean is the same up to
    sampling noise, and it is reproducible anywhere in about a second."""
    from icub_drake.dirt.spec import WORKSPACE
    from icub_drake.truth_frames import teacher_demos

    poses, _ = teacher_demos(task, n_plans, table_z, np.random.default_rng(seed))
    return centred(mean_frames(poses), WORKSPACE.center)


def make_condition_estimator(job: EpisodeJob, table_z: float):
    """(estimator callable, uses_dirt) for the job's condition."""
    if job.condition == "truth":
        from icub_drake.truth_frames import TruthEstimator

        return TruthEstimator(job.task, table_z, job.seed), True
    if job.condition == "blind":
        if job.blind_frames is None:
            raise ValueError("a blind episode needs blind_frames (see blind_frames()); got None")
        return BlindEstimator(job.task, job.blind_frames), False
    if job.condition in ("cnn", "paper"):
        if job.checkpoint is None:
            raise ValueError(f"a {job.condition} episode needs a checkpoint; got None")
        from icub_drake.perception.estimator import load_estimator

        return load_estimator(job.checkpoint, num_threads=1), False
    raise ValueError(f"condition {job.condition!r}; expected one of {CONDITIONS}")


def run_episode(job: EpisodeJob) -> dict:
    """Simulate the job's episode (no video, replay or run folder) and return its row; any exception
    becomes a ``failed`` row naming it. An ``interrupted`` episode's row keeps that status (the caller
    drops it: the episode is to run again)."""
    warnings.simplefilter("ignore")  # workers share the terminal with the progress bar
    start = time.perf_counter()
    try:
        from icub_drake.config import load_scenario
        from icub_drake.dirt.sampling import sample_dirt
        from icub_drake.simulate import load_models, simulate_episode

        scenario = load_scenario(job.scenario)
        estimator, uses_dirt = make_condition_estimator(job, scenario.table.xyz[2])
        spec = sample_dirt(np.random.default_rng(job.seed), job.task)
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
    return row_from_metrics(job.task, job.condition, job.seed, metrics)


def timing_dict(name: str) -> dict:
    """The PassTiming of a `TIMINGS` name as a plain dict (for campaign.json)."""
    return dataclasses.asdict(TIMINGS[name])

"""Who reads the image: the four ways an episode's frames are chosen, and the one factory that makes them.

- ``cnn`` — the shipped estimator (or another checkpoint of the default architecture) reads the image.
- ``paper`` — the paper's two-AlexNet configuration (a checkpoint of arch ``paper``).
- ``truth`` — the frames the scripted teacher would choose for the dirt as it is now (`TruthEstimator`):
  perception taken out, control left.
- ``blind`` — `BlindEstimator`: the image ignored; the true task and always the same frames, the mean of
  the task's teacher frames moved to the workspace centre (`blind_frames`). A lower bound for perception.

Each is a FrameEstimator callable: image (240, 320, 3) uint8 → (task, frames (3, 3) rows x, y, θ), or with
``uses_dirt`` (image, remaining DirtSpec) → the same.

A network reads the image as the reference head would see it (`CanonicalView`, unless ``view="camera"``):
the scenario's head pose and table height are known, so each image is first carried to the view of the
default scenario, the one every network here was trained on most.

A network reads the task of the episode, not of the look (`EpisodeTask`, unless ``task_per_look``): the
table holds ink or lentils from the first look to the last, so every look is evidence about one task.

Where both arms work, each arm has its own estimator, in its own frame: the right arm's reads the right
half of the table, the left arm's the left half mirrored through y = 0, as the right arm would see it
(the arms are mirror images, `icub_drake.learning.mirror`), and returns frames in that mirrored frame. A
network reads the arm's view (`CanonicalView.of(scenario, side=...)`), the teacher the arm's half of the
dirt (`ArmDirt`); `make_estimator` then returns {side: estimator}.
"""

from __future__ import annotations

import numpy as np

from icub_drake.config import Scenario, default_checkpoint
from icub_drake.tasks import TASKS

CONDITIONS = ("cnn", "truth", "blind", "paper")
VIEWS = ("canonical", "camera")
# The blind frames: the mean over this many teacher plans per task, drawn from this seed.
BLIND_PLANS = 100
BLIND_SEED = 0


def make_estimator(kind: str, task: str, scenario: Scenario, seed: int, checkpoint=None, *, fixed_frames=None,
                   task_per_look: bool = False, view: str = "canonical"):
    """(estimator callable, uses_dirt) for `kind` in `CONDITIONS`; one per episode (a network's keeps the
    episode's task evidence, `EpisodeTask`).

    checkpoint: the cnn's (default: the shipped one for the scenario, `config.default_checkpoint`) or the
    paper's (required); fixed_frames: the blind condition's (3, 3) frames (default: `blind_frames(task,
    table_z)`); seed: the teacher's draws (truth); task_per_look: a network's task from each look alone, as
    the paper reads it; view: what a network reads,
    "canonical" (the image carried to the default scenario's head pose and table height, `CanonicalView`)
    or "camera" (the camera's image as it is). Where both arms work it returns ({side: estimator}, uses_dirt),
    each in its arm's frame reading its arm's view (view must be "canonical")."""
    if view not in VIEWS:
        raise ValueError(f"view = {view!r}; expected one of {', '.join(VIEWS)}")
    if scenario.both_arms:
        if view != "canonical":
            raise ValueError(f"view = {view!r}: where both arms work each reads its arm's view; expected 'canonical'")
        shared: dict = {}  # the network's weights and the blind frames, made once for both arms
        made = {side: _make_one(kind, task, scenario, seed, checkpoint, fixed_frames, task_per_look, view, side, shared)
                for side in scenario.arms}
        return {side: estimator for side, (estimator, _) in made.items()}, made[scenario.arms[0]][1]
    return _make_one(kind, task, scenario, seed, checkpoint, fixed_frames, task_per_look, view, None)


def _make_one(kind, task, scenario, seed, checkpoint, fixed_frames, task_per_look, view, side, shared=None):
    """One estimator reading `view`; side: None (the whole table), or the arm whose half it reads; `shared`:
    what estimators of the same episode may share, filled on first use (a network's read only)."""
    shared = {} if shared is None else shared
    table_z = scenario.table.xyz[2]
    if kind == "truth":
        from icub_drake.truth_frames import TruthEstimator

        truth = TruthEstimator(task, table_z, seed)
        return (truth if side is None else ArmDirt(truth, side)), True
    if kind == "blind":
        if fixed_frames is None and "blind" not in shared:
            shared["blind"] = blind_frames(task, table_z)
        return BlindEstimator(task, shared["blind"] if fixed_frames is None else fixed_frames), False
    if kind in ("cnn", "paper"):
        if checkpoint is None and kind == "paper":
            raise ValueError("the paper condition needs the paper-architecture checkpoint; got None")
        from icub_drake.perception.estimator import load_estimator

        if "network" not in shared:
            shared["network"] = load_estimator(default_checkpoint(scenario) if checkpoint is None else checkpoint,
                                                num_threads=1)
        network = shared["network"]
        if view == "canonical":
            from icub_drake.perception.canonical_view import CanonicalView

            canonical = CanonicalView.of(scenario, side=side)
            if not canonical.identity:
                network = ViewedNetwork(network, canonical)
        return (network if task_per_look else EpisodeTask(network)), False
    raise ValueError(f"frames = {kind!r}; expected one of {', '.join(CONDITIONS)}")


class ViewedNetwork:
    """A network (``read``: image → (task probabilities (2,), frames (3, 3)); called: image → (task, frames))
    that reads `view(image)` instead of the image: the camera's image carried to another view."""

    def __init__(self, network, view):
        self.network, self.view = network, view

    def read(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        from icub_drake.perception.estimator import check_image

        return self.network.read(self.view(check_image(rgb)))

    def __call__(self, rgb: np.ndarray) -> tuple[str, np.ndarray]:
        prob, frames = self.read(rgb)
        return TASKS[int(np.argmax(prob))], frames


class ArmDirt:
    """A FrameEstimator callable (image, dirt) → (task, frames) that hands `estimator` arm `side`'s half of
    the remaining dirt (`dirt.whole_table.split`), the left's mirrored into the right arm's frame."""

    def __init__(self, estimator, side: str):
        self.estimator, self.side = estimator, side

    def __call__(self, rgb: np.ndarray, dirt=None) -> tuple[str, np.ndarray]:
        from icub_drake.dirt.whole_table import arm_half

        return self.estimator(rgb, None if dirt is None else arm_half(dirt, self.side))


class EpisodeTask:
    """FrameEstimator callable image → (task, frames (3, 3)) around a network's `read` (image → (task
    probabilities (2,), frames)): the frames of this look, and the task most probable under all the looks
    of the episode so far.

    The task is the table's and does not change while it is cleaned, so the looks' probabilities multiply
    (Bayes' rule for a fixed hidden class, the looks' errors taken as independent): the task is the argmax
    of their summed logs. A fresh table is the network's surest reading (the data set's fresh tables are
    all read right); a nearly clean one, a few lentils or a faint trace, its least sure, and one such look
    no longer outvotes the first. Each probability is floored at `FLOOR` so that no single look is
    certain: later looks that agree can still overturn a wrong first one. One instance per episode;
    `look_task` is the latest look's own reading."""

    FLOOR = 1e-6

    def __init__(self, network):
        self.network = network
        self.log_evidence = np.zeros(len(TASKS))  # the summed log probabilities of the looks so far
        self.look_task: str | None = None

    def __call__(self, rgb: np.ndarray) -> tuple[str, np.ndarray]:
        prob, frames = self.network.read(rgb)
        self.look_task = TASKS[int(np.argmax(prob))]
        log_p = np.log(np.clip(np.asarray(prob, float), self.FLOOR, 1.0))
        self.log_evidence = self.log_evidence + log_p
        return TASKS[int(np.argmax(self.log_evidence))], frames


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

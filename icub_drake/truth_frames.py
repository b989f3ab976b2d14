"""Ground-truth frames: the three reference frames the scripted teacher would choose for a dirt.

`--frames truth` drives the robot with these instead of the CNN's, to separate perception errors from
control errors. The teacher plans a demonstration for the dirt as it is now; the paper's post-processing
of that plan's sponge path gives the frames, exactly as for the recorded demonstrations.
"""

from __future__ import annotations

import warnings

import numpy as np

from icub_drake.demonstrations.teacher import Teacher
from icub_drake.dirt.spec import WORKSPACE, DirtSpec
from icub_drake.learning.postprocess import process_recording

SAMPLE_DT = 0.02  # s, the recording rate of the demonstrations
ATTEMPTS = 6  # the teacher's random choices sometimes leave the reachable region: it draws again, as for the dataset


def teacher_frames(spec: DirtSpec, table_z: float, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """(frames (3, 3) rows (x, y, θ), X (200, 4) the post-processed path) the teacher would demonstrate.

    Raises ValueError when none of `ATTEMPTS` plans stays reachable."""
    for attempt in range(ATTEMPTS):
        try:
            plan = Teacher(table_z).plan(spec, rng)
            break
        except ValueError:
            if attempt == ATTEMPTS - 1:
                raise
    times, p_W, _, _ = plan.sample(SAMPLE_DT)
    X, poses = process_recording(times, p_W, table_height=table_z)
    return poses, X


class TruthEstimator:
    """FrameEstimator callable (image, remaining dirt) → (task, frames): the teacher's frames.

    When nothing is left to clean (or the teacher finds no reachable plan for it) it returns the previous
    frames (the robot repeats its last pass, as the
    paper's robot did three passes regardless); before any dirt was seen, a short wipe at the workspace
    centre. Seeded, so episodes repeat.
    """

    def __init__(self, task: str, table_z: float, seed: int = 0):
        self.task, self.table_z = task, table_z
        self._rng = np.random.default_rng(seed)
        c = WORKSPACE.center
        self._last = np.array([[c[0], c[1] - 0.05, np.pi / 2], [c[0], c[1], np.pi / 2], [c[0], c[1] + 0.05, np.pi / 2]])

    def __call__(self, rgb: np.ndarray, dirt: DirtSpec | None):
        if dirt is not None:
            try:
                self._last, _ = teacher_frames(dirt, self.table_z, self._rng)
            except ValueError as exc:  # what is left is out of the teacher's reach: repeat the last pass
                warnings.warn(f"no reachable teacher plan for the remaining dirt ({exc}); repeating the last frames")
        return self.task, self._last.copy()


def teacher_demos(task: str, n: int, table_z: float, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """`n` teacher plans for dirt sampled from `rng`, post-processed: poses (n, 3, 3) rows (x, y, θ) and
    X (n, 200, 4) the [t, x, y, z] contact paths (not executed on the robot).

    A dirt the teacher finds no reachable plan for is replaced by a new draw, as the data set does."""
    from icub_drake.dirt.sampling import sample_dirt

    poses, X = [], []
    while len(X) < n:
        try:
            p, x = teacher_frames(sample_dirt(rng, task), table_z, rng)
        except ValueError:
            continue
        poses.append(p)
        X.append(x)
    return np.array(poses), np.array(X)


def teacher_tp_gmms(n_per_task: int, table_z: float, seed: int = 0, n_components: int = 5) -> dict:
    """TP-GMMs fitted on `n_per_task` teacher plans per task (`teacher_demos`).

    A quick model for tests and for trying the loop without a dataset; the shipped models are fitted on
    recorded demonstrations (`icub-drake train`).
    """
    from icub_drake.learning.task_frames import task_frames
    from icub_drake.learning.tp_gmm import TaskParameterizedGMM

    rng = np.random.default_rng(seed)
    models = {}
    for task in ("wipe", "sweep"):
        poses, X = teacher_demos(task, n_per_task, table_z, rng)
        A, b = task_frames(poses, z=table_z)
        models[task] = TaskParameterizedGMM(n_components=n_components).fit(X, A, b)
    return models

"""`FrameEstimator`: looks at the table once per pass and latches the task and its three frames.

Inference runs in events, never on a port read: at initialization and at the start of every pass
(``t = offset + k · pass_period``) the system samples ``rgb_image``, calls its estimator and stores the
result in its discrete state; the output only reads that state. The estimator is any callable from an
image to (task, frames) — the CNN of `icub_drake.perception` — or, to separate perception from control
errors, a callable of the image and the true remaining dirt (``uses_dirt=True``, the ``dirt`` input:
see `RemainingDirt`) giving the frames the teacher would choose.
"""

from __future__ import annotations

from typing import Callable

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.systems.sensors import ImageRgba8U

from icub_drake.tasks import TASKS

# What a look latches when the image shows nothing left to clean (the pass is skipped; code 2).
NOTHING = "none"
_CODES = TASKS + (NOTHING,)
# Layout of the task_frames vector: [task code, x1, y1, θ1, x2, y2, θ2, x3, y3, θ3].
TASK_FRAMES_SIZE = 10

Estimator = Callable[..., tuple[str, np.ndarray]]


def pack_task_frames(task: str, frames: np.ndarray) -> np.ndarray:
    """(10,) vector from a task name and frames (3, 3) rows (x, y, θ) in the root frame."""
    frames = np.asarray(frames, dtype=float)
    if task not in _CODES:
        raise ValueError(f"task {task!r}; expected one of {_CODES}")
    if frames.shape != (3, 3) or not np.all(np.isfinite(frames)):
        raise ValueError(f"frames have shape {frames.shape}; expected (3, 3) finite rows (x, y, theta)")
    return np.r_[_CODES.index(task), frames.ravel()]


def unpack_task_frames(vector: np.ndarray) -> tuple[str, np.ndarray]:
    """Inverse of `pack_task_frames`: (task, frames (3, 3)); task is `NOTHING` for a skipped pass."""
    vector = np.asarray(vector, dtype=float)
    return _CODES[int(round(vector[0]))], vector[1:].reshape(3, 3)


class FrameEstimator(LeafSystem):
    """Latches ``task_frames`` (10,) from ``rgb_image`` at initialization and every `pass_period` s.

    .. pydrake_system::

        name: FrameEstimator
        input_ports:
        - rgb_image
        output_ports:
        - task_frames

    estimator: image (H, W, 3) uint8 → (task, frames (3, 3)) (with ``uses_dirt``: (image, DirtSpec or
    None) → ...); pass_period: s between looks (the length of a pass); offset: s of the first periodic
    look after the one at initialization (default one period); clean_check: image → bool, True when
    the image shows nothing left to clean (`icub_drake.clean_table.CleanTableCheck`): then the look
    latches `NOTHING` with the previous frames and the estimator is not asked (None: always ask).
    """

    def __init__(self, estimator: Estimator, pass_period: float, width: int = 320, height: int = 240,
                 offset: float | None = None, uses_dirt: bool = False, clean_check=None):
        super().__init__()
        if not pass_period > 0:
            raise ValueError(f"pass_period = {pass_period!r}; expected a positive duration in seconds")
        self._estimator, self._clean_check = estimator, clean_check
        self._image = self.DeclareAbstractInputPort("rgb_image", Value(ImageRgba8U(width, height)))
        self._dirt = self.DeclareAbstractInputPort("dirt", Value[object](None)) if uses_dirt else None
        self._state = self.DeclareDiscreteState(np.r_[0.0, np.zeros(9)])
        self.DeclareStateOutputPort("task_frames", self._state)
        self.DeclareInitializationDiscreteUpdateEvent(self._look)
        self.DeclarePeriodicDiscreteUpdateEvent(pass_period, pass_period if offset is None else offset, self._look)

    def _look(self, context, discrete_state):
        rgb = np.ascontiguousarray(self._image.Eval(context).data[:, :, :3])
        if self._clean_check is not None and self._clean_check(rgb):
            state = discrete_state.get_mutable_vector(self._state)
            state.SetAtIndex(0, float(_CODES.index(NOTHING)))
            return
        if self._dirt is None:
            task, frames = self._estimator(rgb)
        else:
            task, frames = self._estimator(rgb, self._dirt.Eval(context))
        discrete_state.get_mutable_vector(self._state).SetFromVector(pack_task_frames(task, frames))

"""Error measures of the paper: trajectory absolute mean error and frame position / angle errors.

The paper's "absolute mean error" (AME) of a trajectory is the mean over time-aligned samples of the
Euclidean distance between generated and demonstrated positions (3.3 cm on its test set); Table I gives
the same for the predicted reference frames: mean position distance and mean absolute angle difference,
per frame (initial, intermediate, final).
"""

from __future__ import annotations

import numpy as np

from ._validation import as_array


def trajectory_error(predicted, reference) -> np.ndarray:
    """Mean Euclidean distance over time-aligned samples.

    predicted, reference (..., n_steps, n_dims), same shape (metres in, metres out) -> (...).
    """
    predicted = as_array(predicted, "predicted", range(2, 8), "(..., n_steps, n_dims)")
    reference = as_array(reference, "reference", range(2, 8), "(..., n_steps, n_dims)")
    if predicted.shape != reference.shape:
        raise ValueError(
            f"predicted and reference must have the same shape (..., n_steps, n_dims); "
            f"got {predicted.shape} and {reference.shape}"
        )
    return np.linalg.norm(predicted - reference, axis=-1).mean(-1)


def wrap_angle(angle) -> np.ndarray:
    """Angles wrapped to (-pi, pi]."""
    wrapped = np.mod(np.asarray(angle, dtype=float) + np.pi, 2.0 * np.pi) - np.pi
    # mod maps +pi to -pi; the half-open interval keeps +pi.
    return np.where(wrapped == -np.pi, np.pi, wrapped)


def frame_errors(predicted_poses, true_poses) -> tuple[np.ndarray, np.ndarray]:
    """Position and angle errors of planar frames.

    predicted_poses, true_poses (..., n_frames, 3) as (x, y, theta)
    -> position error (..., n_frames) in the units of x, y; angle error (..., n_frames), |wrapped
    difference| in [0, pi]. Averaging over the leading axes gives Table I's per-frame AMEs.
    """
    predicted = as_array(predicted_poses, "predicted_poses", range(1, 8), "(..., n_frames, 3)")
    true = as_array(true_poses, "true_poses", range(1, 8), "(..., n_frames, 3)")
    if predicted.shape != true.shape or predicted.shape[-1] != 3:
        raise ValueError(
            f"predicted_poses and true_poses must have the same shape (..., n_frames, 3); "
            f"got {predicted.shape} and {true.shape}"
        )
    position = np.linalg.norm(predicted[..., :2] - true[..., :2], axis=-1)
    angle = np.abs(wrap_angle(predicted[..., 2] - true[..., 2]))
    return position, angle

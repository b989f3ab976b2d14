"""Input checks shared by the learning modules.

Every check raises ``ValueError`` naming the argument, what it got and what was expected, so that a
mistake in a caller's array plumbing surfaces at the public boundary rather than as a broadcasting
error deep inside EM.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

# A frame matrix whose condition number exceeds this cannot be inverted to useful precision: local
# coordinates A^-1 (x - b) would carry errors of order cond * eps.
MAX_CONDITION = 1e12


class NotFittedError(ValueError, AttributeError):
    """An estimator was used before ``fit`` (a ``ValueError``, as in scikit-learn)."""


def as_array(value, name: str, ndim: int | Sequence[int], shape_doc: str) -> np.ndarray:
    """Return ``value`` as a finite float array of rank ``ndim``, else raise naming ``name``."""
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a numeric array of shape {shape_doc}; got {type(value).__name__}") from exc
    ranks = (ndim,) if isinstance(ndim, int) else tuple(ndim)
    if array.ndim not in ranks:
        raise ValueError(f"{name} must have shape {shape_doc}; got shape {array.shape} (rank {array.ndim})")
    if not np.all(np.isfinite(array)):
        bad = tuple(int(i) for i in np.argwhere(~np.isfinite(array))[0])
        raise ValueError(f"{name} must be finite (no NaN/inf); got {array[bad]} at index {bad}")
    return array


def check_shape(array: np.ndarray, name: str, expected: tuple, shape_doc: str) -> None:
    """Raise unless ``array.shape`` equals ``expected`` (``None`` entries match anything)."""
    ok = array.ndim == len(expected) and all(e is None or e == s for e, s in zip(expected, array.shape))
    if not ok:
        raise ValueError(f"{name} must have shape {shape_doc}; got shape {array.shape}")


def check_increasing(t: np.ndarray, name: str) -> None:
    """Raise unless ``t`` (..., n_steps) is strictly increasing along its last axis."""
    steps = np.diff(t, axis=-1)
    if np.any(steps <= 0):
        where = tuple(int(i) for i in np.argwhere(steps <= 0)[0])
        raise ValueError(
            f"{name} must be strictly increasing in time; at index {where[:-1] + (where[-1] + 1,)} "
            f"it goes from {t[where]:.6g} to {t[where[:-1] + (where[-1] + 1,)]:.6g}"
        )


def check_frames(A: np.ndarray, b: np.ndarray, name_A: str = "A", name_b: str = "b") -> None:
    """Raise unless every frame ``(A, b)`` is invertible and leaves the time coordinate alone.

    ``A`` (..., n_dims, n_dims), ``b`` (..., n_dims). Time must pass through every frame unchanged
    (``A[0] = A[:, 0] = e_0``, ``b[0] = 0``) because GMR conditions each frame's model on the global
    time; any other invertible spatial block (scaling, shear, reflection) is allowed.
    """
    lead = A.shape[:-2]
    e0 = np.zeros(A.shape[-1])
    e0[0] = 1.0
    time_ok = (
        np.all(np.abs(A[..., 0, :] - e0) <= 1e-12, axis=-1)
        & np.all(np.abs(A[..., :, 0] - e0) <= 1e-12, axis=-1)
        & (np.abs(b[..., 0]) <= 1e-12)
    )
    if not np.all(time_ok):
        idx = tuple(int(i) for i in np.argwhere(~time_ok)[0])
        raise ValueError(
            f"{name_A}{list(idx)} / {name_b}{list(idx)} must leave time unchanged: expected "
            f"{name_A}[..., 0, :] = {name_A}[..., :, 0] = [1, 0, ..., 0] and {name_b}[..., 0] = 0; "
            f"got row {A[idx][0]}, column {A[idx][:, 0]}, b[0] = {b[idx][0]}"
        )
    if A.size:
        cond = np.linalg.cond(A.reshape((-1,) + A.shape[-2:])).reshape(lead)
        bad = ~(cond < MAX_CONDITION)
        if np.any(bad):
            idx = tuple(int(i) for i in np.argwhere(bad)[0])
            raise ValueError(
                f"{name_A}{list(idx)} is singular (condition number {cond[idx]:.3g}); expected an invertible "
                f"({A.shape[-1]}, {A.shape[-1]}) frame matrix with condition number below {MAX_CONDITION:.0e}"
            )


def check_positive_int(value, name: str, minimum: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}; got {value!r}")
    return int(value)


def check_nonnegative(value, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.number)) or not value >= 0:
        raise ValueError(f"{name} must be a number >= 0; got {value!r}")
    return float(value)

"""Fitted TP-GMMs on disk: one npz holding a model per task (the format `icub-drake train` ships).

Arrays: ``<task>_priors`` (n_components,), ``<task>_means`` (n_frames, n_components, n_dims),
``<task>_covariances`` (n_frames, n_components, n_dims, n_dims), floating point; optionally
``<task>_demos`` (n_demos,) integers, the demo indices fitted, and ``frame_z`` () floating point, the height
the table frames were given. `load_tp_gmms` refuses any other array, dtype, shape or a value that is not
finite, naming the array and what was expected.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np

from icub_drake.tasks import TASKS

from ._validation import MAX_CONDITION
from .tp_gmm import TaskParameterizedGMM

N_FRAMES = 4  # the root and the three task frames
N_DIMS = 4  # t, x, y, z
MODEL_ARRAYS = ("priors", "means", "covariances")  # <task>_<name>, each task's model
FORMAT_HELP = "<task>_priors, <task>_means, <task>_covariances, optionally <task>_demos and frame_z"


def load_tp_gmms(path, tasks=TASKS) -> tuple[dict, float | None]:
    """({task: fitted TaskParameterizedGMM}, frame_z or None); errors name the file and what is wrong."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"TP-GMM file {path} not found")
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise ValueError(f"TP-GMM file {path} is not a readable npz ({exc})") from None
    _check_arrays(path, arrays)
    models = {}
    for task in tasks:
        keys = [f"{task}_{name}" for name in MODEL_ARRAYS]
        missing = [k for k in keys if k not in arrays]
        if missing:
            raise ValueError(f"TP-GMM file {path} lacks {missing[0]!r}; expected {keys} for task {task!r}")
        priors, means, covs = (arrays[k].astype(float) for k in keys)
        models[task] = _model(path, task, priors, means, covs)
    frame_z = None
    if "frame_z" in arrays:
        z = arrays["frame_z"].astype(float)
        if z.shape != () or not np.isfinite(z):
            raise ValueError(f"TP-GMM file {path}: frame_z is {z.ravel()[:4]} (shape {z.shape}); expected one finite "
                             f"height in metres")
        frame_z = float(z)
    return models, frame_z


def _check_arrays(path: Path, arrays: dict) -> None:
    """Refuse an array the format does not have, or one of another dtype: floating point, but integer demo
    indices (a vector of them, none negative). Shapes and values of the models: `_model`."""
    known = {f"{task}_{name}" for task in TASKS for name in (*MODEL_ARRAYS, "demos")} | {"frame_z"}
    unknown = sorted(set(arrays) - known)
    if unknown:
        raise ValueError(f"TP-GMM file {path} holds an array {unknown[0]!r}; expected only {FORMAT_HELP} "
                         f"(task: {', '.join(TASKS)})")
    for key, array in arrays.items():
        if key.endswith("_demos"):
            if not np.issubdtype(array.dtype, np.integer):
                raise ValueError(f"TP-GMM file {path}: {key} has dtype {array.dtype}; expected integer demo indices")
            if array.ndim != 1:
                raise ValueError(f"TP-GMM file {path}: {key} has shape {array.shape}; expected a vector of demo indices")
            if np.any(array < 0):
                raise ValueError(f"TP-GMM file {path}: {key} holds {array.min()}; expected demo indices >= 0")
        elif not np.issubdtype(array.dtype, np.floating):
            raise ValueError(f"TP-GMM file {path}: {key} has dtype {array.dtype}; expected floating-point numbers")


def _model(path: Path, task: str, priors, means, covs) -> TaskParameterizedGMM:
    """The task's model, after the checks that make GMR well defined: priors a distribution, every
    covariance symmetric positive definite, the shapes of a model over [t, x, y, z] in N_FRAMES frames."""
    where = f"TP-GMM file {path}: {task}"
    if means.ndim != 3 or means.shape[0] != N_FRAMES or means.shape[2] != N_DIMS:
        raise ValueError(f"{where}_means has shape {means.shape}; expected ({N_FRAMES} frames, components, {N_DIMS} dims)")
    n_frames, n_components, n_dims = means.shape
    if priors.shape != (n_components,) or covs.shape != (n_frames, n_components, n_dims, n_dims):
        raise ValueError(f"{where} arrays have inconsistent shapes {priors.shape}, {means.shape}, {covs.shape}; "
                         f"expected ({n_components},), {means.shape}, {(n_frames, n_components, n_dims, n_dims)}")
    for name, array in zip(MODEL_ARRAYS, (priors, means, covs)):
        if not np.all(np.isfinite(array)):
            index = [int(i) for i in np.argwhere(~np.isfinite(array))[0]]
            raise ValueError(f"{where} holds non-finite values: {task}_{name}{index} is {array[tuple(index)]}; "
                             f"expected finite numbers")
    if np.any(priors <= 0) or abs(priors.sum() - 1.0) > 1e-6:
        raise ValueError(f"{where}_priors are {np.round(priors, 6).tolist()}; expected positive weights summing to 1")
    for f in range(n_frames):
        for k in range(n_components):
            c = covs[f, k]
            if not np.allclose(c, c.T, rtol=1e-9, atol=1e-12):
                raise ValueError(f"{where}_covariances[{f}, {k}] is not symmetric")
            try:
                np.linalg.cholesky(c)
            except np.linalg.LinAlgError:
                raise ValueError(f"{where}_covariances[{f}, {k}] is not positive definite "
                                 f"(eigenvalues {np.round(np.linalg.eigvalsh(c), 9).tolist()})") from None
            cond = np.linalg.cond(c)
            if not cond < MAX_CONDITION:  # GMR inverts it: beyond this, to no useful precision
                raise ValueError(f"{where}_covariances[{f}, {k}] has condition number {cond:.3g}; expected one "
                                 f"below {MAX_CONDITION:.0e}")
    model = TaskParameterizedGMM(n_components=n_components)
    model.priors_, model.means_, model.covariances_ = priors, means, covs
    model.n_iter_, model.log_likelihoods_ = 0, np.zeros(0)
    return model

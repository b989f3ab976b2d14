"""Fitted TP-GMMs on disk: one npz holding a model per task (the format `icub-drake train` ships).

Arrays: ``<task>_priors`` (n_components,), ``<task>_means`` (n_frames, n_components, n_dims),
``<task>_covariances`` (n_frames, n_components, n_dims, n_dims), optionally ``<task>_demos`` (the demo
indices fitted) and ``frame_z`` (the height the table frames were given).
"""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np

from .tp_gmm import TaskParameterizedGMM

TASKS = ("wipe", "sweep")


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
    models = {}
    for task in tasks:
        keys = [f"{task}_priors", f"{task}_means", f"{task}_covariances"]
        missing = [k for k in keys if k not in arrays]
        if missing:
            raise ValueError(f"TP-GMM file {path} lacks {missing[0]!r}; expected {keys} for task {task!r}")
        priors, means, covs = (np.asarray(arrays[k], float) for k in keys)
        n_frames, n_components, n_dims = means.shape
        if priors.shape != (n_components,) or covs.shape != (n_frames, n_components, n_dims, n_dims):
            raise ValueError(f"TP-GMM file {path}: {task} arrays have inconsistent shapes "
                             f"{priors.shape}, {means.shape}, {covs.shape}")
        if not (np.all(np.isfinite(priors)) and np.all(np.isfinite(means)) and np.all(np.isfinite(covs))):
            raise ValueError(f"TP-GMM file {path}: {task} holds non-finite values")
        model = TaskParameterizedGMM(n_components=n_components)
        model.priors_, model.means_, model.covariances_ = priors, means, covs
        model.n_iter_, model.log_likelihoods_ = 0, np.zeros(0)
        models[task] = model
    frame_z = float(arrays["frame_z"]) if "frame_z" in arrays else None
    return models, frame_z

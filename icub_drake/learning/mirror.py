"""The left arm's side of the table as the mirror image of the right's (pure numpy).

The iCub is mirror-symmetric through the root frame's x-z plane (y = 0): at equal joint angles the left
arm's hand is the right arm's reflected, ``p -> (x, -y, z)`` (to 1 µm over 200 random postures; tests/test_two_arms.py).
A right-arm skill therefore becomes a left-arm skill by reflecting everything it is written in:

- table points (x, y) -> (x, -y); planar poses (x, y, θ) -> (x, -y, -θ);
- trajectories ``[t, x, y, z]`` -> ``[t, x, -y, z]``;
- rotations R -> S R S with S = diag(1, -1, 1) (a proper rotation again: the mirror image of a frame,
  its y axis turned back);
- a TP-GMM: each frame's local Gaussians reflected in y. Fitting the mirrored demonstrations in their
  mirrored frames gives exactly this model, since every step of the fit (the time-based initialisation,
  EM, the regularisation λI) commutes with an orthogonal map of the data.

Every map is its own inverse.
"""

from __future__ import annotations

import copy

import numpy as np

from .tp_gmm import TaskParameterizedGMM

S = np.diag([1.0, -1.0, 1.0])  # the reflection y -> -y of the root frame


def mirror_points(points) -> np.ndarray:
    """Points (..., 2) or (..., 3) with their y (column 1) negated."""
    p = np.array(points, dtype=float)
    if p.ndim < 1 or p.shape[-1] not in (2, 3):
        raise ValueError(f"points have shape {p.shape}; expected (..., 2) or (..., 3) root-frame coordinates")
    p[..., 1] *= -1.0
    return p


def mirror_poses(poses) -> np.ndarray:
    """Planar poses (..., 3) as (x, y, θ) -> (x, −y, −θ)."""
    p = np.array(poses, dtype=float)
    if p.ndim < 1 or p.shape[-1] != 3:
        raise ValueError(f"poses have shape {p.shape}; expected (..., 3) as (x, y, theta)")
    p[..., 1:] *= -1.0
    return p


def mirror_rotations(R) -> np.ndarray:
    """Rotation matrices (..., 3, 3) -> S R S."""
    R = np.asarray(R, dtype=float)
    if R.shape[-2:] != (3, 3):
        raise ValueError(f"rotations have shape {R.shape}; expected (..., 3, 3)")
    return S @ R @ S


def mirror_trajectories(X) -> np.ndarray:
    """Trajectories (..., n_steps, 4) as [t, x, y, z] -> [t, x, −y, z]."""
    X = np.array(X, dtype=float)
    if X.ndim < 2 or X.shape[-1] != 4:
        raise ValueError(f"trajectories have shape {X.shape}; expected (..., n_steps, 4) as [t, x, y, z]")
    X[..., 2] *= -1.0
    return X


def mirror_tp_gmm(model: TaskParameterizedGMM) -> TaskParameterizedGMM:
    """The TP-GMM of the mirrored skill (data [t, x, y, z]): a new fitted model, `model` untouched.

    means_ (n_frames, K, 4) get their y negated, covariances_ (n_frames, K, 4, 4) the y row and column."""
    if not hasattr(model, "means_"):
        raise ValueError("mirror_tp_gmm needs a fitted TP-GMM (it has no means_)")
    if model.means_.shape[-1] != 4:
        raise ValueError(f"the TP-GMM's data has {model.means_.shape[-1]} dimensions; expected 4 as [t, x, y, z]")
    flip = np.array([1.0, 1.0, -1.0, 1.0])
    mirrored = copy.deepcopy(model)
    mirrored.means_ = model.means_ * flip
    mirrored.covariances_ = model.covariances_ * flip[:, None] * flip[None, :]
    mirrored._local_gmr = None  # the cached per-frame regression belongs to the unmirrored Gaussians
    return mirrored

"""Gaussian mixture regression and the product of Gaussians: the one implementation of both.

:func:`gmr` conditions a mixture on some of its dimensions (pbdlib ``GMR.m``); the plain
:class:`~icub_drake.learning.gmm.GaussianMixture` and both retrieval variants of the task-parameterized
model call it. Activation weights are computed in the log domain (Cholesky + log-sum-exp), so inputs far
from every component still give finite, normalised weights.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ._validation import as_array
from .gmm import log_gaussian_pdf, normalise_log


def inv_small(M: np.ndarray) -> np.ndarray:
    """Inverse of a stack of matrices M (..., n, n); closed form (adjugate / determinant) for n <= 3.

    numpy's batched ``inv`` spends about a microsecond of LAPACK call overhead per matrix; GMR fuses
    hundreds of 2x2 / 3x3 covariances per trajectory, where the explicit formula is ~20x faster and,
    for the well-conditioned (regularised) covariances used here, as accurate.
    """
    n = M.shape[-1]
    if n == 1:
        return 1.0 / M
    if n == 2:
        a, b, c, d = M[..., 0, 0], M[..., 0, 1], M[..., 1, 0], M[..., 1, 1]
        adj = np.stack([np.stack([d, -b], -1), np.stack([-c, a], -1)], -2)
        return adj / (a * d - b * c)[..., None, None]
    if n == 3:
        a, b, c = M[..., 0, 0], M[..., 0, 1], M[..., 0, 2]
        d, e, f = M[..., 1, 0], M[..., 1, 1], M[..., 1, 2]
        g, h, i = M[..., 2, 0], M[..., 2, 1], M[..., 2, 2]
        out = np.empty_like(M)
        out[..., 0, 0], out[..., 0, 1], out[..., 0, 2] = e * i - f * h, c * h - b * i, b * f - c * e
        out[..., 1, 0], out[..., 1, 1], out[..., 1, 2] = f * g - d * i, a * i - c * g, c * d - a * f
        out[..., 2, 0], out[..., 2, 1], out[..., 2, 2] = d * h - e * g, b * g - a * h, a * e - b * d
        det = a * out[..., 0, 0] + b * out[..., 1, 0] + c * out[..., 2, 0]
        out /= det[..., None, None]
        return out
    return np.linalg.inv(M)


def _split_dims(n_dims: int, in_dims: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    idx = np.asarray(in_dims, dtype=int).reshape(-1)
    if idx.size == 0 or idx.size >= n_dims or np.any(idx < 0) or np.any(idx >= n_dims) or len(set(idx)) < idx.size:
        raise ValueError(
            f"in_dims must be distinct indices in [0, {n_dims}) leaving at least one output; got {list(idx)}"
        )
    out = np.setdiff1d(np.arange(n_dims), idx)
    return idx, out


def gmr(priors, means, covariances, X_in, in_dims=(0,), reg=0.0):
    """Condition a Gaussian mixture on ``X_in``; moment-match the conditional mixture.

    priors (n_components,); means (..., n_components, n_dims);
    covariances (..., n_components, n_dims, n_dims) (leading axes: a batch of mixtures sharing priors);
    X_in (n_steps, n_in) or (n_steps,) when n_in = 1; in_dims: the n_in conditioning dims;
    reg: added to the output covariance (pbdlib's diagRegularizationFactor).
    Returns mean (..., n_steps, n_out), cov (..., n_steps, n_out, n_out), outputs in increasing dim order.
    """
    priors = np.asarray(priors, dtype=float)
    means = np.asarray(means, dtype=float)
    covariances = np.asarray(covariances, dtype=float)
    n_dims = means.shape[-1]
    i, o = _split_dims(n_dims, in_dims)
    X_in = as_array(X_in, "X_in", (1, 2), f"(n_steps, {i.size}) or (n_steps,)")
    if X_in.ndim == 1:
        X_in = X_in[:, None]
    if X_in.shape[1] != i.size:
        raise ValueError(f"X_in must have shape (n_steps, {i.size}); got shape {X_in.shape}")

    mu_i, mu_o = means[..., i], means[..., o]
    s_ii = covariances[..., i[:, None], i]
    s_oi = covariances[..., o[:, None], i]
    s_oo = covariances[..., o[:, None], o]

    with np.errstate(divide="ignore"):
        log_h = log_gaussian_pdf(X_in, mu_i, s_ii) + np.log(priors)[:, None]
    h = normalise_log(log_h, axis=-2)[0]  # (..., K, n_steps)

    # Regression matrices Sigma_oi Sigma_ii^-1, via a solve with the symmetric Sigma_ii.
    gain = np.matmul(s_oi, inv_small(s_ii))  # (..., K, n_out, n_in)
    diff = X_in[None, :, :] - mu_i[..., :, None, :]  # (..., K, n_steps, n_in)
    cond_mean = mu_o[..., :, None, :] + np.matmul(diff, np.swapaxes(gain, -1, -2))  # (..., K, n_steps, n_out)
    cond_cov = s_oo - np.matmul(gain, np.swapaxes(s_oi, -1, -2))  # (..., K, n_out, n_out)

    mean = (h[..., None] * cond_mean).sum(-3)
    # Spread of the component means around the mixture mean, written centred to avoid cancellation.
    dev = cond_mean - mean[..., None, :, :]
    spread = (h[..., None, None] * (dev[..., :, None] * dev[..., None, :])).sum(-4)
    n_out = o.size
    within = np.matmul(np.swapaxes(h, -1, -2), cond_cov.reshape(cond_cov.shape[:-2] + (n_out * n_out,)))
    cov = within.reshape(within.shape[:-1] + (n_out, n_out)) + spread
    if reg:
        cov = cov + reg * np.eye(o.size)
    return mean, cov


def gaussian_product(means, covariances, axis=0):
    """Product of Gaussians along ``axis`` (precision-weighted fusion), normalised to a Gaussian.

    means (..., n_dims), covariances (..., n_dims, n_dims); ``axis`` is an axis of ``means`` other than
    its last (e.g. -3 for means (n_batch, n_frames, n_steps, n_dims)).
    Returns mean and covariance with that axis removed.
    """
    means = np.asarray(means, dtype=float)
    covariances = np.asarray(covariances, dtype=float)
    axis = axis % means.ndim
    if axis == means.ndim - 1:
        raise ValueError(f"axis must index a leading axis of means {means.shape}, not the n_dims axis")
    precisions = inv_small(covariances)
    info = np.matmul(precisions, means[..., None])[..., 0]
    cov = inv_small(precisions.sum(axis))
    mean = np.matmul(cov, info.sum(axis)[..., None])[..., 0]
    return mean, cov

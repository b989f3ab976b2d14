"""Task-parameterized GMM (Calinon) with GMR retrieval, exactly as pbdlib-matlab's ``demo_TPGMR01``.

Fitting projects every demonstration into each of its frames, ``X_j = A_j^-1 (xi - b_j)``, and fits one
GMM per frame with shared responsibilities (:func:`icub_drake.learning.gmm.fit_em`). Retrieval for new
frames has two variants:

- ``"product-then-gmr"``: map each component of each frame to the global frame (``A mu + b``,
  ``A Sigma A^T + reg I``), multiply over frames per component, then GMR on time (+ ``reg`` on the output).
- ``"gmr-then-product"``: GMR on time in every frame (+ ``reg``), map each frame's conditional Gaussian
  to the global frame, multiply over frames at every time step.

Time convention. Column 0 of the data is time and frames must leave it unchanged. The model is agnostic
to its units, but ``reg`` (pbdlib: 1e-4) is absolute, so the time scale is a modelling choice made by the
caller, who passes the same scaled time to :meth:`fit` and :meth:`reproduce`. pbdlib's demo scales its
time by 0.1 before anything else (the reference test does the same); this project's post-processing
uses 0.01 ... 2.0 (:func:`icub_drake.learning.postprocess.phase_time` says why).
"""

from __future__ import annotations

import numpy as np

from ._validation import NotFittedError, as_array, check_frames, check_increasing, check_shape
from .gmm import check_em_params, fit_em
from .gmr import gaussian_product, gmr

METHODS = ("product-then-gmr", "gmr-then-product")


def to_local(X, A, b):
    """Express each demonstration in each of its frames.

    X (n_demos, n_steps, n_dims); A (n_demos, n_frames, n_dims, n_dims); b (n_demos, n_frames, n_dims)
    -> (n_frames, n_demos * n_steps, n_dims), samples ordered demo by demo.
    """
    n_demos, n_steps, n_dims = X.shape
    centred = X[:, None, :, :] - b[:, :, None, :]  # (n_demos, n_frames, n_steps, n_dims)
    local = np.swapaxes(np.linalg.solve(A, np.swapaxes(centred, -1, -2)), -1, -2)
    return np.ascontiguousarray(np.swapaxes(local, 0, 1).reshape(A.shape[1], n_demos * n_steps, n_dims))


class TaskParameterizedGMM:
    """TP-GMM: one GMM per task frame, fitted jointly by EM, reproduced by GMR on time.

    Parameters
    ----------
    n_components : int, K (the paper uses 5).
    reg : float, added to every covariance in init, M-step and retrieval (pbdlib 1e-4).
    max_iter : int, at most this many EM iterations (pbdlib 100).
    tol : float, stop once the average log-likelihood rises by less than this (pbdlib 1e-5),
        checked only after more than 5 iterations.
    init : "time" (pbdlib's equal time bins) or "random".
    random_state : seed or ``numpy.random.Generator``, used by ``init="random"`` only.

    Attributes
    ----------
    priors_ (n_components,); means_ (n_frames, n_components, n_dims);
    covariances_ (n_frames, n_components, n_dims, n_dims); n_iter_;
    log_likelihoods_ (n_iter_,): average log-likelihood per sample, from each E-step.
    """

    def __init__(self, n_components=5, reg=1e-4, max_iter=100, tol=1e-5, init="time", random_state=None):
        self.n_components = n_components
        self.reg = reg
        self.max_iter = max_iter
        self.tol = tol
        self.init = init
        self.random_state = random_state

    def fit(self, X, A, b) -> "TaskParameterizedGMM":
        """Fit to demonstrations with their frames; returns self.

        X (n_demos, n_steps, n_dims), column 0 time (strictly increasing per demo);
        A (n_demos, n_frames, n_dims, n_dims); b (n_demos, n_frames, n_dims).
        """
        check_em_params(self)
        X = as_array(X, "X", 3, "(n_demos, n_steps, n_dims)")
        n_demos, n_steps, n_dims = X.shape
        if n_dims < 2:
            raise ValueError(f"X must have shape (n_demos, n_steps, n_dims) with n_dims >= 2 (time + outputs); got {X.shape}")
        A = as_array(A, "A", 4, "(n_demos, n_frames, n_dims, n_dims)")
        check_shape(A, "A", (n_demos, None, n_dims, n_dims), f"(n_demos, n_frames, n_dims, n_dims) = ({n_demos}, n_frames, {n_dims}, {n_dims})")
        if A.shape[1] < 1:
            raise ValueError(f"A must hold at least one frame per demo; got shape {A.shape}")
        b = as_array(b, "b", 3, "(n_demos, n_frames, n_dims)")
        check_shape(b, "b", A.shape[:3], f"(n_demos, n_frames, n_dims) = {A.shape[:3]}")
        check_increasing(X[..., 0], "X[..., 0] (time)")
        check_frames(A, b)
        if n_demos * n_steps < self.n_components:
            raise ValueError(
                f"X has {n_demos * n_steps} samples (n_demos * n_steps); expected at least "
                f"n_components={self.n_components}"
            )
        rng = np.random.default_rng(self.random_state)
        X_local = to_local(X, A, b)
        self.priors_, self.means_, self.covariances_, lls = fit_em(
            X_local, self.n_components, self.reg, self.max_iter, self.tol, self.init, rng
        )
        self.log_likelihoods_ = np.asarray(lls)
        self.n_iter_ = len(lls)
        self._local_gmr = None
        return self

    def _check_fitted(self):
        if not hasattr(self, "means_"):
            raise NotFittedError(f"This {type(self).__name__} is not fitted yet; call fit(X, A, b) first")

    def _check_reproduce_input(self, t, A, b, method):
        if method not in METHODS:
            raise ValueError(f"method must be one of {METHODS}; got {method!r}")
        n_frames, _, n_dims = self.means_.shape
        t = as_array(t, "t", 1, "(n_steps,)")
        if t.size < 1:
            raise ValueError("t must have shape (n_steps,) with n_steps >= 1; got an empty array")
        check_increasing(t, "t")
        doc_A = f"(n_frames, n_dims, n_dims) = ({n_frames}, {n_dims}, {n_dims}) or with a leading batch axis"
        A = as_array(A, "A", (3, 4), doc_A)
        check_shape(A, "A", (None,) * (A.ndim - 3) + (n_frames, n_dims, n_dims), doc_A)
        doc_b = f"{A.shape[:-1]} to match A"
        b = as_array(b, "b", A.ndim - 1, doc_b)
        check_shape(b, "b", A.shape[:-1], doc_b)
        check_frames(A, b)
        return t, A, b

    def _local_regression(self, t):
        """Per-frame GMR on time, (n_frames, n_steps, n_dims - 1) and covariances, for the last ``t`` seen.

        It depends on the model and ``t`` only, not on the frames, so it is shared by a batch and kept
        for the next call: a robot reproduces every trajectory on the same time grid. ``fit`` clears it.
        """
        cached = getattr(self, "_local_gmr", None)
        if cached is not None and cached[0].shape == t.shape and np.array_equal(cached[0], t):
            return cached[1], cached[2]
        mean, cov = gmr(self.priors_, self.means_, self.covariances_, t, in_dims=(0,), reg=self.reg)
        self._local_gmr = (t.copy(), mean, cov)
        return mean, cov

    def reproduce(self, t, A, b, method="product-then-gmr"):
        """Retrieve the trajectory for new frames.

        t (n_steps,), time as used in fit; A (n_frames, n_dims, n_dims), b (n_frames, n_dims), or a batch
        A (n_batch, n_frames, n_dims, n_dims), b (n_batch, n_frames, n_dims); method as in the module doc.
        Returns mean (n_steps, n_dims - 1), cov (n_steps, n_dims - 1, n_dims - 1), with the leading
        n_batch axis when a batch was given.
        """
        self._check_fitted()
        t, A, b = self._check_reproduce_input(t, A, b, method)
        n_dims = self.means_.shape[-1]
        reg_eye = self.reg * np.eye(n_dims)
        if method == "product-then-gmr":
            # (..., n_frames, K, n_dims [, n_dims]) in the global frame, then fused over frames.
            A_ = A[..., :, None, :, :]
            mu = np.matmul(A_, self.means_[..., None])[..., 0] + b[..., :, None, :]
            sigma = np.matmul(np.matmul(A_, self.covariances_), np.swapaxes(A_, -1, -2)) + reg_eye
            mu, sigma = gaussian_product(mu, sigma, axis=-3)
            return gmr(self.priors_, mu, sigma, t, in_dims=(0,), reg=self.reg)
        local_mean, local_cov = self._local_regression(t)
        A_oo = A[..., :, None, 1:, 1:]  # (..., n_frames, 1, n_out, n_out)
        mu = np.matmul(A_oo, local_mean[..., None])[..., 0] + b[..., :, None, 1:]
        sigma = np.matmul(np.matmul(A_oo, local_cov), np.swapaxes(A_oo, -1, -2))
        return gaussian_product(mu, sigma, axis=-3)

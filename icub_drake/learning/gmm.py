"""Gaussian mixture model: log-domain EM on data seen from one or several frames.

The EM here works on *local* data ``X_local (n_frames, n_samples, n_dims)``: the same samples
expressed in every frame. A sample's likelihood under component ``i`` is the product over frames of
``N(X_local[j, n] | means[j, i], covariances[j, i])`` (pbdlib's tensor GMM). A plain GMM is the case
``n_frames = 1``, so :class:`GaussianMixture` and the task-parameterized model share this code.

Densities are evaluated through Cholesky factors and combined with log-sum-exp: a product of 4 frames'
densities over thousands of points underflows in the linear domain long before it does here.
"""

from __future__ import annotations

import numpy as np
from scipy.special import logsumexp

from ._validation import NotFittedError, as_array, check_nonnegative, check_positive_int

LOG_2PI = np.log(2.0 * np.pi)
# pbdlib stops on a small LL change only after this many iterations.
MIN_ITER = 5
INITS = ("time", "random")


def log_gaussian_pdf(X: np.ndarray, means: np.ndarray, covariances: np.ndarray) -> np.ndarray:
    """Log density of each sample under each Gaussian.

    X (..., n_samples, n_dims); means (..., n_components, n_dims);
    covariances (..., n_components, n_dims, n_dims) -> (..., n_components, n_samples).
    Leading axes broadcast.
    """
    chol = np.linalg.cholesky(covariances)
    # Inverting the small triangular factors once is far cheaper than a solve per sample.
    chol_inv = np.linalg.inv(chol)
    diff = X[..., None, :, :] - means[..., :, None, :]
    z = np.matmul(diff, np.swapaxes(chol_inv, -1, -2))
    maha = np.einsum("...d,...d->...", z, z)
    log_det = 2.0 * np.log(np.diagonal(chol, axis1=-2, axis2=-1)).sum(-1)
    return -0.5 * (X.shape[-1] * LOG_2PI + log_det[..., None] + maha)


def normalise_log(log_w: np.ndarray, axis: int):
    """``exp(log_w)`` normalised along ``axis``, and the log of the normaliser (log-sum-exp).

    Shifting by the maximum first keeps the largest term at exp(0) = 1, so neither the weights nor the
    normaliser underflow however small the densities are. One exp serves both outputs.
    """
    peak = np.max(log_w, axis=axis, keepdims=True)
    peak = np.where(np.isfinite(peak), peak, 0.0)
    w = np.exp(log_w - peak)
    total = w.sum(axis=axis, keepdims=True)
    w /= total
    return w, np.squeeze(np.log(total) + peak, axis=axis)


def em_features(X_local):
    """Per-sample features that turn EM's sums into two matrix products.

    X_local (n_frames, n_samples, n_dims) -> features (n_frames * n_dims * (n_dims + 3) / 2, n_samples)
    holding every frame's upper triangle of ``x x^T`` then ``x``, and offset (n_frames, n_dims). Data are
    centred per frame on ``offset`` so that second moments minus squared means lose no precision to large
    coordinates. A Mahalanobis distance is then ``<x x^T, L> - 2 <x, L mu> + mu^T L mu`` and the M-step's
    moments are ``resp @ features.T``: one BLAS product each, instead of a pass per frame and component.
    """
    offset = X_local.mean(1)
    centred = np.swapaxes(X_local - offset[:, None, :], 1, 2)  # (n_frames, n_dims, n_samples)
    n_frames, n_dims, n_samples = centred.shape
    rows, cols = np.triu_indices(n_dims)
    features = np.concatenate([centred[:, rows] * centred[:, cols], centred], axis=1)
    return features.reshape(-1, n_samples), offset


def e_step(features, offset, priors, means, covariances):
    """Responsibilities and average log-likelihood of the tensor GMM.

    features, offset from :func:`em_features`; priors (n_components,); means (n_frames, n_components, n_dims);
    covariances (n_frames, n_components, n_dims, n_dims)
    -> (resp (n_components, n_samples), average log-likelihood per sample).
    """
    n_frames, n_components, n_dims = means.shape
    rows, cols = np.triu_indices(n_dims)
    chol = np.linalg.cholesky(covariances)
    chol_inv = np.linalg.inv(chol)
    precision = np.matmul(np.swapaxes(chol_inv, -1, -2), chol_inv)
    mu = means - offset[:, None, :]
    prec_mu = np.matmul(precision, mu[..., None])[..., 0]  # (n_frames, K, n_dims)
    # Off-diagonal products appear twice in x^T L x but once among the features.
    quad_w = precision[..., rows, cols] * np.where(rows == cols, 1.0, 2.0)
    weights = np.concatenate([quad_w, -2.0 * prec_mu], axis=-1)  # (n_frames, K, n_feat / n_frames)
    weights = np.swapaxes(weights, 0, 1).reshape(n_components, -1)
    log_det = 2.0 * np.log(np.diagonal(chol, axis1=-2, axis2=-1)).sum(-1)  # (n_frames, K)
    const = np.einsum("pkd,pkd->k", mu, prec_mu) + log_det.sum(0) + n_frames * n_dims * LOG_2PI
    with np.errstate(divide="ignore"):
        log_joint = -0.5 * (weights @ features + const[:, None]) + np.log(priors)[:, None]
    resp, log_norm = normalise_log(log_joint, axis=0)
    return resp, float(log_norm.mean())


def m_step(features, offset, resp, reg):
    """Weighted priors, means and covariances (+ reg * I), as pbdlib's ``EM_tensorGMM``.

    features, offset from :func:`em_features`; resp (n_components, n_samples)
    -> priors (n_components,), means (n_frames, n_components, n_dims),
    covariances (n_frames, n_components, n_dims, n_dims).
    """
    n_frames, n_dims = offset.shape
    n_components = resp.shape[0]
    rows, cols = np.triu_indices(n_dims)
    weight_sum = resp.sum(1)
    priors = weight_sum / resp.shape[1]
    # A component that lost every sample would divide by zero; the floor leaves it inert instead.
    weights = resp / np.maximum(weight_sum, np.finfo(float).tiny)[:, None]
    moments = np.swapaxes((weights @ features.T).reshape(n_components, n_frames, -1), 0, 1)
    mu = moments[..., rows.size:]  # (n_frames, K, n_dims)
    second = np.empty((n_frames, n_components, n_dims, n_dims))
    second[..., rows, cols] = moments[..., : rows.size]
    second[..., cols, rows] = moments[..., : rows.size]
    covariances = second - mu[..., :, None] * mu[..., None, :] + reg * np.eye(n_dims)
    return priors, mu + offset[:, None, :], covariances


def time_based_init(X_local, n_components, reg):
    """pbdlib's ``init_tensorGMM_timeBased``: K equal time bins on coordinate 0.

    Bins are ``[sep_i, sep_{i+1})`` over ``linspace(min t, max t, K + 1)``, so the sample at the very
    last time falls in none (kept for exactness). Each bin gives a mean and an unbiased covariance per
    frame plus ``reg * I``; priors are proportional to the bin counts.
    """
    t = X_local[0, :, 0]
    sep = np.linspace(t.min(), t.max(), n_components + 1)
    n_frames, _, n_dims = X_local.shape
    priors = np.empty(n_components)
    means = np.empty((n_frames, n_components, n_dims))
    covariances = np.empty((n_frames, n_components, n_dims, n_dims))
    for i in range(n_components):
        in_bin = (t >= sep[i]) & (t < sep[i + 1])
        count = int(in_bin.sum())
        if count < 2:
            raise ValueError(
                f"time bin {i} of {n_components} holds {count} samples; expected at least 2 per component "
                f"for the time-based init (use fewer components or more samples per time span)"
            )
        data = X_local[:, in_bin, :]
        means[:, i] = data.mean(1)
        diff = data - means[:, i, None, :]
        covariances[:, i] = np.matmul(np.swapaxes(diff, -1, -2), diff) / (count - 1) + reg * np.eye(n_dims)
        priors[i] = count
    return priors / priors.sum(), means, covariances


def random_init(X_local, n_components, reg, rng):
    """Means at distinct random samples, each frame's data covariance / K, equal priors."""
    n_frames, n_samples, n_dims = X_local.shape
    idx = rng.choice(n_samples, size=n_components, replace=False)
    means = X_local[:, idx, :].copy()
    diff = X_local - X_local.mean(1, keepdims=True)
    cov = np.matmul(np.swapaxes(diff, -1, -2), diff) / max(n_samples - 1, 1)
    covariances = np.repeat(cov[:, None] / n_components, n_components, axis=1) + reg * np.eye(n_dims)
    return np.full(n_components, 1.0 / n_components), means, covariances


def fit_em(X_local, n_components, reg, max_iter, tol, init, rng):
    """Initialise then run EM to pbdlib's stopping rule.

    The average LL is recorded in each E-step (before that iteration's M-step); EM stops when its
    signed change is below ``tol`` after more than ``MIN_ITER`` iterations, or after ``max_iter``.
    Returns (priors, means, covariances, log_likelihoods list).
    """
    if init == "time":
        params = time_based_init(X_local, n_components, reg)
    else:
        params = random_init(X_local, n_components, reg, rng)
    features, offset = em_features(X_local)
    lls: list[float] = []
    for it in range(1, max_iter + 1):
        resp, ll = e_step(features, offset, *params)
        lls.append(ll)
        params = m_step(features, offset, resp, reg)
        if it > MIN_ITER and (ll - lls[-2] < tol or np.isnan(ll)):
            break
    return (*params, lls)


def ll_drop_bound(covariances, reg) -> float:
    """Most the average LL can fall in one EM iteration because of the regularisation.

    covariances (n_frames, n_components, n_dims, n_dims): the regularised M-step result ``S + reg I``.
    Unregularised EM never lowers the LL. Adding ``reg I`` to ``S`` leaves priors and means alone, only
    shrinks Mahalanobis distances, and raises each component's log-determinant by
    ``sum_d log(lambda_d / (lambda_d - reg))`` (lambda: eigenvalues of ``S + reg I``), summed over frames;
    a log-sum-exp over components falls by at most the largest of these halves.
    """
    lam = np.linalg.eigvalsh(covariances)
    with np.errstate(divide="ignore"):
        per_component = np.log(lam / np.maximum(lam - reg, 0.0)).sum(-1).sum(0)
    return float(0.5 * per_component.max())


def check_em_params(estimator) -> None:
    """Validate the shared EM hyperparameters of a mixture estimator."""
    check_positive_int(estimator.n_components, "n_components")
    check_nonnegative(estimator.reg, "reg")
    check_positive_int(estimator.max_iter, "max_iter")
    check_nonnegative(estimator.tol, "tol")
    if estimator.init not in INITS:
        raise ValueError(f"init must be one of {INITS}; got {estimator.init!r}")


class GaussianMixture:
    """Plain GMM fitted by the same EM as the task-parameterized model (one frame, A = I).

    Parameters: n_components; reg (added to every covariance, as pbdlib); max_iter; tol (stop on an
    average-LL change below it); init ("time": equal bins on column 0, "random"); random_state.
    Learned: priors_ (n_components,), means_ (n_components, n_dims),
    covariances_ (n_components, n_dims, n_dims), n_iter_, log_likelihoods_ (n_iter_,).
    """

    def __init__(self, n_components=5, reg=1e-4, max_iter=100, tol=1e-5, init="time", random_state=None):
        self.n_components = n_components
        self.reg = reg
        self.max_iter = max_iter
        self.tol = tol
        self.init = init
        self.random_state = random_state

    def fit(self, X) -> "GaussianMixture":
        """X (n_samples, n_dims). Returns self."""
        check_em_params(self)
        X = as_array(X, "X", 2, "(n_samples, n_dims)")
        if X.shape[0] < self.n_components:
            raise ValueError(
                f"X has {X.shape[0]} samples; expected at least n_components={self.n_components}"
            )
        rng = np.random.default_rng(self.random_state)
        priors, means, covs, lls = fit_em(
            X[None], self.n_components, self.reg, self.max_iter, self.tol, self.init, rng
        )
        self.priors_, self.means_, self.covariances_ = priors, means[0], covs[0]
        self.log_likelihoods_ = np.asarray(lls)
        self.n_iter_ = len(lls)
        return self

    def _check_fitted(self):
        if not hasattr(self, "means_"):
            raise NotFittedError(f"This {type(self).__name__} is not fitted yet; call fit(X) first")

    def score_samples(self, X) -> np.ndarray:
        """Log density of each sample, X (n_samples, n_dims) -> (n_samples,)."""
        self._check_fitted()
        X = as_array(X, "X", 2, f"(n_samples, {self.means_.shape[1]})")
        log_joint = log_gaussian_pdf(X, self.means_, self.covariances_) + np.log(self.priors_)[:, None]
        return logsumexp(log_joint, axis=0)

    def regress(self, X_in, in_dims=(0,), reg=0.0):
        """GMR: condition on ``X_in (n_steps, len(in_dims))`` (or (n_steps,) for one input).

        Returns mean (n_steps, n_out), cov (n_steps, n_out, n_out); outputs are the other dims in order.
        """
        from .gmr import gmr

        self._check_fitted()
        return gmr(self.priors_, self.means_, self.covariances_, X_in, in_dims=in_dims, reg=reg)

"""GMR and the plain GMM against the independent `gmr` package, and the Gaussian product."""

import numpy as np
import pytest

from icub_drake.learning.gmm import GaussianMixture, log_gaussian_pdf
from icub_drake.learning.gmr import gaussian_product, gmr, inv_small
from icub_drake.learning.tp_gmm import TaskParameterizedGMM

gmr_package = pytest.importorskip("gmr", reason="the dev dependency `gmr` cross-checks our GMR")


def _spiral(n_demos=6, n_steps=100, seed=0):
    rng = np.random.default_rng(seed)
    t = np.linspace(0.002, 0.2, n_steps)
    X = np.empty((n_demos, n_steps, 3))
    X[..., 0] = t
    phase = 20 * t
    X[..., 1] = np.cos(phase) + rng.normal(0, 0.05, (n_demos, n_steps))
    X[..., 2] = np.sin(phase) * phase + rng.normal(0, 0.05, (n_demos, n_steps))
    return X


def test_one_identity_frame_tp_gmm_equals_gmr_package():
    X = _spiral()
    A = np.broadcast_to(np.eye(3), (X.shape[0], 1, 3, 3))
    b = np.zeros((X.shape[0], 1, 3))
    model = TaskParameterizedGMM(n_components=4).fit(X, A, b)
    t = np.linspace(0.0, 0.21, 57)
    reference = gmr_package.GMM(
        n_components=4, priors=model.priors_, means=model.means_[0], covariances=model.covariances_[0]
    ).predict(np.array([0]), t[:, None])
    for method in ("product-then-gmr", "gmr-then-product"):
        # With one identity frame both variants are plain GMR; they differ only in where reg goes.
        mean, _ = model.reproduce(t, A[0], b[0], method=method)
        if method == "gmr-then-product":
            np.testing.assert_allclose(mean, reference, rtol=0, atol=1e-10)
        else:  # product-then-gmr adds reg * I to the component covariances before conditioning
            gmm_reg = gmr_package.GMM(
                n_components=4, priors=model.priors_, means=model.means_[0],
                covariances=model.covariances_[0] + model.reg * np.eye(3),
            )
            np.testing.assert_allclose(mean, gmm_reg.predict(np.array([0]), t[:, None]), rtol=0, atol=1e-10)


def test_gaussian_mixture_regress_equals_gmr_package_and_conditional_covariance():
    X = _spiral().reshape(-1, 3)
    model = GaussianMixture(n_components=5).fit(X)
    reference = gmr_package.GMM(5, model.priors_, model.means_, model.covariances_)
    x_in = np.column_stack([np.linspace(0.01, 0.19, 30), np.linspace(-1, 1, 30)])
    mean, cov = model.regress(x_in, in_dims=(0, 1))
    np.testing.assert_allclose(mean, reference.predict(np.array([0, 1]), x_in), rtol=0, atol=1e-10)
    # Conditional covariance of the mixture: moments of gmr's conditional GMM at one point.
    cond = reference.condition(np.array([0, 1]), x_in[7])
    spread = sum(p * np.outer(m - mean[7], m - mean[7]) for p, m in zip(cond.priors, cond.means))
    expected = sum(p * c for p, c in zip(cond.priors, cond.covariances)) + spread
    np.testing.assert_allclose(cov[7], expected, rtol=1e-9, atol=1e-14)


def test_gmm_score_samples_matches_gmr_package_density():
    X = _spiral().reshape(-1, 3)
    model = GaussianMixture(n_components=3).fit(X)
    reference = gmr_package.GMM(3, model.priors_, model.means_, model.covariances_)
    np.testing.assert_allclose(np.exp(model.score_samples(X[:20])), reference.to_probability_density(X[:20]), rtol=1e-9)


def test_gmr_weights_stay_finite_far_from_every_component():
    # Linear-domain weights underflow to 0/0 here; log-domain ones pick the nearest component.
    priors = np.array([0.5, 0.5])
    means = np.array([[0.0, 0.0], [1.0, 10.0]])
    covs = np.array([np.eye(2) * 1e-6, np.eye(2) * 1e-6])
    mean, cov = gmr(priors, means, covs, np.array([50.0]))
    np.testing.assert_allclose(mean, [[10.0]])
    assert np.all(np.isfinite(cov))


def test_gaussian_product_of_two_1d_gaussians():
    mean, cov = gaussian_product(np.array([[0.0], [2.0]]), np.array([[[1.0]], [[3.0]]]), axis=0)
    np.testing.assert_allclose(cov, [[0.75]])
    np.testing.assert_allclose(mean, [0.5])


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_inv_small_matches_numpy(n):
    rng = np.random.default_rng(n)
    M = rng.normal(size=(7, 5, n, n))
    M = M @ np.swapaxes(M, -1, -2) + 0.1 * np.eye(n)
    np.testing.assert_allclose(inv_small(M), np.linalg.inv(M), rtol=1e-10, atol=1e-12)


def test_log_gaussian_pdf_matches_scipy():
    from scipy.stats import multivariate_normal

    rng = np.random.default_rng(3)
    cov = np.array([[2.0, 0.3], [0.3, 0.5]])
    x = rng.normal(size=(10, 2))
    got = log_gaussian_pdf(x, np.array([[0.1, -0.2]]), cov[None])[0]
    np.testing.assert_allclose(got, multivariate_normal([0.1, -0.2], cov).logpdf(x), rtol=1e-12)

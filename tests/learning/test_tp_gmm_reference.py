"""TP-GMM against the figures pbdlib-matlab's demo_TPGMR01 produces on its Data02 set.

pbdlib-matlab (GPL-3) is not redistributed here: set ``PBDLIB_DATA02`` to an ``.npz`` made from its
``demos/data/Data02.mat`` (arrays ``X`` (4, 200, 3), ``A`` (4, 2, 3, 3), ``b`` (4, 2, 3); docs/system.md
says how) and these tests run; without it they skip. The expected figures are pbdlib-matlab's own,
run under Octave 7.3.
"""

import os
from pathlib import Path

import numpy as np
import pytest

from icub_drake.learning.metrics import trajectory_error
from icub_drake.learning.tp_gmm import TaskParameterizedGMM

REFERENCE = os.environ.get("PBDLIB_DATA02")
# pbdlib scales time by 0.1 before anything else; our model takes time as given.
TIME_SCALE = 0.1
ATOL = 1e-5


@pytest.fixture(scope="module")
def data02():
    if REFERENCE is None:
        pytest.skip("PBDLIB_DATA02 is not set (the path of pbdlib-matlab's Data02 as .npz)")
    if not Path(REFERENCE).is_file():
        pytest.fail(f"PBDLIB_DATA02={REFERENCE} is not a file")
    d = np.load(REFERENCE)
    X = d["X"].copy()
    X[..., 0] *= TIME_SCALE
    return X, d["A"], d["b"]


@pytest.fixture(scope="module")
def model_k3(data02):
    X, A, b = data02
    return TaskParameterizedGMM(n_components=3).fit(X, A, b)


def test_em_iterations_and_log_likelihood_trace(model_k3):
    assert model_k3.n_iter_ == 6
    np.testing.assert_allclose(
        model_k3.log_likelihoods_, [1.779672, 1.913219, 1.964727, 1.979834, 1.980768, 1.980008], atol=ATOL
    )


def test_priors_and_means(model_k3):
    np.testing.assert_allclose(model_k3.priors_, [0.395113, 0.260413, 0.344474], atol=ATOL)
    for frame in range(2):
        np.testing.assert_allclose(model_k3.means_[frame, :, 0], [0.042069, 0.103327, 0.165383], atol=ATOL)
    np.testing.assert_allclose(model_k3.means_[0, :, 1], [-0.025732, 0.730881, 2.40585], atol=ATOL)
    np.testing.assert_allclose(model_k3.means_[0, :, 2], [0.536927, 2.232134, 3.15786], atol=ATOL)


@pytest.mark.parametrize(
    "method, expected",
    [
        ("gmr-then-product", [0.186771, 0.128087, 0.086704, 0.125319]),
        ("product-then-gmr", [0.189487, 0.122023, 0.081628, 0.122040]),
    ],
)
def test_per_demo_reproduction_errors(data02, model_k3, method, expected):
    X, A, b = data02
    mean, cov = model_k3.reproduce(X[0, :, 0], A, b, method=method)  # all 4 demos as one batch
    errors = trajectory_error(mean, X[..., 1:])
    np.testing.assert_allclose(errors, expected, atol=ATOL)
    assert cov.shape == (4, 200, 2, 2)
    assert np.all(np.linalg.eigvalsh(cov) > 0)


def test_sample_points_gmr_then_product(data02, model_k3):
    X, A, b = data02
    mean, _ = model_k3.reproduce(X[0, :, 0], A[0], b[0], method="gmr-then-product")
    np.testing.assert_allclose(
        mean[[0, 99, 199]], [[-0.805901, -0.800363], [-0.955164, -0.050007], [-0.368754, 0.360787]], atol=ATOL
    )


def test_batch_equals_single_reproductions(data02, model_k3):
    X, A, b = data02
    for method in ("gmr-then-product", "product-then-gmr"):
        batch_mean, batch_cov = model_k3.reproduce(X[0, :, 0], A, b, method=method)
        for n in range(4):
            mean, cov = model_k3.reproduce(X[0, :, 0], A[n], b[n], method=method)
            np.testing.assert_allclose(batch_mean[n], mean, rtol=0, atol=1e-12)
            np.testing.assert_allclose(batch_cov[n], cov, rtol=0, atol=1e-12)


@pytest.mark.parametrize("n_components", [2, 4, 5, 6])
def test_other_component_counts_are_consistent(data02, n_components):
    X, A, b = data02
    model = TaskParameterizedGMM(n_components=n_components).fit(X, A, b)
    assert 6 <= model.n_iter_ <= 100
    lls = model.log_likelihoods_
    # EM raises the LL except for the regularisation-sized dip that ends it (1.980768 -> 1.980008 at K=3).
    assert np.all(np.diff(lls)[:-1] > -1e-3)
    # Either the stopping rule fired on the last step or the iteration cap did (K = 6 creeps on).
    assert lls[-1] - lls[-2] < model.tol or model.n_iter_ == model.max_iter
    np.testing.assert_allclose(model.priors_.sum(), 1.0, atol=1e-12)
    # Time means are ordered, as the time-based init places them, and shared by both frames.
    assert np.all(np.diff(model.means_[0, :, 0]) > 0)
    np.testing.assert_allclose(model.means_[0, :, 0], model.means_[1, :, 0], atol=1e-12)
    for method in ("gmr-then-product", "product-then-gmr"):
        mean, _ = model.reproduce(X[0, :, 0], A, b, method=method)
        assert trajectory_error(mean, X[..., 1:]).mean() < 0.3

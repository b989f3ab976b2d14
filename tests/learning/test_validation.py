"""Bad input gets a ValueError naming the argument and the expected shape."""

import numpy as np
import pytest

from icub_drake.learning.gmm import GaussianMixture
from icub_drake.learning.synthetic import make_wipe_demos
from icub_drake.learning.tp_gmm import TaskParameterizedGMM


@pytest.fixture(scope="module")
def demos():
    return make_wipe_demos(4, n_steps=30, random_state=1)


@pytest.fixture(scope="module")
def fitted(demos):
    return TaskParameterizedGMM(n_components=3).fit(*demos)


def test_wrong_rank_of_X(demos):
    X, A, b = demos
    with pytest.raises(ValueError, match=r"X must have shape \(n_demos, n_steps, n_dims\); got shape \(120, 4\)"):
        TaskParameterizedGMM().fit(X.reshape(-1, 4), A, b)


def test_A_not_matching_X(demos):
    X, A, b = demos
    with pytest.raises(ValueError, match=r"A must have shape \(n_demos, n_frames, n_dims, n_dims\) = \(4, n_frames, 4, 4\); got shape \(3, 4, 4, 4\)"):
        TaskParameterizedGMM().fit(X, A[:3], b)


def test_b_not_matching_A(demos):
    X, A, b = demos
    with pytest.raises(ValueError, match=r"b must have shape \(n_demos, n_frames, n_dims\) = \(4, 4, 4\); got shape \(4, 3, 4\)"):
        TaskParameterizedGMM().fit(X, A, b[:, :3])


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_data(demos, bad):
    X, A, b = demos
    X = X.copy()
    X[2, 5, 1] = bad
    with pytest.raises(ValueError, match=r"X must be finite \(no NaN/inf\); got .* at index \(2, 5, 1\)"):
        TaskParameterizedGMM().fit(X, A, b)


def test_singular_A(demos):
    X, A, b = demos
    A = A.copy()
    A[1, 2, 2, :] = 0.0
    A[1, 2, 2, 1] = A[1, 2, 1, 1]
    A[1, 2, 2, 2] = A[1, 2, 1, 2]
    with pytest.raises(ValueError, match=r"A\[1, 2\] is singular \(condition number .*\); expected an invertible \(4, 4\)"):
        TaskParameterizedGMM().fit(X, A, b)


def test_frame_that_moves_time(demos):
    X, A, b = demos
    b = b.copy()
    b[0, 1, 0] = 0.5
    with pytest.raises(ValueError, match=r"must leave time unchanged"):
        TaskParameterizedGMM().fit(X, A, b)


def test_fewer_samples_than_components(demos):
    X, A, b = demos
    with pytest.raises(ValueError, match=r"X has 6 samples \(n_demos \* n_steps\); expected at least n_components=7"):
        TaskParameterizedGMM(n_components=7).fit(X[:2, :3], A[:2], b[:2])


def test_time_bin_too_small_for_init(demos):
    X, A, b = demos
    with pytest.raises(ValueError, match=r"time bin \d+ of 20 holds \d samples; expected at least 2"):
        TaskParameterizedGMM(n_components=20).fit(X[:1], A[:1], b[:1])


def test_time_not_increasing(demos):
    X, A, b = demos
    X = X.copy()
    X[3, 10, 0] = X[3, 9, 0]
    with pytest.raises(ValueError, match=r"X\[\.\.\., 0\] \(time\) must be strictly increasing in time; at index \(3, 10\)"):
        TaskParameterizedGMM().fit(X, A, b)


def test_unfitted_model(demos):
    X, A, b = demos
    with pytest.raises(ValueError, match=r"not fitted yet; call fit\(X, A, b\) first"):
        TaskParameterizedGMM().reproduce(X[0, :, 0], A[0], b[0])
    with pytest.raises(ValueError, match=r"GaussianMixture is not fitted yet"):
        GaussianMixture().regress(np.zeros(3))


def test_reproduce_frames_of_wrong_shape(demos, fitted):
    X, A, b = demos
    with pytest.raises(ValueError, match=r"A must have shape \(n_frames, n_dims, n_dims\) = \(4, 4, 4\).*; got shape \(3, 4, 4\)"):
        fitted.reproduce(X[0, :, 0], A[0, :3], b[0, :3])
    with pytest.raises(ValueError, match=r"b must have shape \(4, 4\) to match A; got shape \(4, 3\)"):
        fitted.reproduce(X[0, :, 0], A[0], b[0, :, :3])


def test_reproduce_time_not_increasing(demos, fitted):
    X, A, b = demos
    with pytest.raises(ValueError, match=r"t must be strictly increasing"):
        fitted.reproduce(X[0, ::-1, 0], A[0], b[0])


def test_unknown_method(demos, fitted):
    X, A, b = demos
    with pytest.raises(ValueError, match=r"method must be one of \('product-then-gmr', 'gmr-then-product'\); got 'gmr'"):
        fitted.reproduce(X[0, :, 0], A[0], b[0], method="gmr")


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"n_components": 0}, r"n_components must be an integer >= 1; got 0"),
        ({"reg": -1.0}, r"reg must be a number >= 0; got -1.0"),
        ({"max_iter": 2.5}, r"max_iter must be an integer >= 1; got 2.5"),
        ({"init": "kmeans"}, r"init must be one of \('time', 'random'\); got 'kmeans'"),
    ],
)
def test_bad_hyperparameters(demos, kwargs, message):
    with pytest.raises(ValueError, match=message):
        TaskParameterizedGMM(**kwargs).fit(*demos)


def test_log_domain_does_not_underflow_on_4_frames_200_steps_70_demos():
    X, A, b = make_wipe_demos(70, n_steps=200, random_state=5)
    model = TaskParameterizedGMM(n_components=5).fit(X, A, b)
    # Each sample's density is a product of 4 four-dimensional Gaussians: linear-domain likelihoods of
    # far-away components are below 1e-308, yet the fit stays finite and the priors a distribution.
    assert np.all(np.isfinite(model.log_likelihoods_))
    assert model.log_likelihoods_[-1] > model.log_likelihoods_[0]
    np.testing.assert_allclose(model.priors_.sum(), 1.0, atol=1e-12)
    mean, cov = model.reproduce(X[0, :, 0], A[:5], b[:5])
    assert np.all(np.isfinite(mean)) and np.all(np.isfinite(cov))


def test_random_init_is_seeded(demos):
    m1 = TaskParameterizedGMM(3, init="random", random_state=4).fit(*demos)
    m2 = TaskParameterizedGMM(3, init="random", random_state=4).fit(*demos)
    np.testing.assert_array_equal(m1.means_, m2.means_)
    assert np.all(np.isfinite(m1.log_likelihoods_))


def test_local_gmr_cache_follows_time_grid_and_refit(demos):
    X, A, b = demos
    model = TaskParameterizedGMM(n_components=3).fit(*demos)
    t1, t2 = X[0, :, 0], X[0, :, 0] * 0.5 + 0.1
    first, _ = model.reproduce(t1, A[0], b[0], method="gmr-then-product")
    other, _ = model.reproduce(t2, A[0], b[0], method="gmr-then-product")
    assert np.abs(other - first).max() > 1e-3
    again, _ = model.reproduce(t1, A[0], b[0], method="gmr-then-product")
    np.testing.assert_array_equal(again, first)
    model.fit(X[:2], A[:2], b[:2])  # refitting must not serve the old model's regression
    refit, _ = model.reproduce(t1, A[0], b[0], method="gmr-then-product")
    fresh, _ = TaskParameterizedGMM(n_components=3).fit(X[:2], A[:2], b[:2]).reproduce(t1, A[0], b[0], method="gmr-then-product")
    np.testing.assert_array_equal(refit, fresh)

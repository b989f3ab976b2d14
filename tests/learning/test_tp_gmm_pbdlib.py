"""TP-GMM against the figures pbdlib-python itself fits and reproduces on demonstrations of this project.

``tests/data/tpgmm_reference/reference.npz`` holds 10 synthetic wipe demonstrations (200 points
[t, x, y, z], the root, initial, intermediate and final frames), the frames of 2 more as new task
parameters, and pbdlib's priors, means, covariances, log-likelihood trace and both retrievals for K = 3
and K = 5. Its README.md names pbdlib's commit, the command that made the numbers (make_reference.py, not
run here) and how that script sets pbdlib to this project's pipeline. These tests run in every clone; the
Data02 test beside them is the optional extra where ``PBDLIB_DATA02`` is set.
"""

from pathlib import Path

import numpy as np
import pytest

from icub_drake.learning.task_frames import frame_poses
from icub_drake.learning.tp_gmm import METHODS, TaskParameterizedGMM

REFERENCE = Path(__file__).resolve().parents[1] / "data" / "tpgmm_reference" / "reference.npz"
ATOL = 1e-5
# Covariances span 1e-8 ... 4e-2 (s², m²), so 1e-5 absolute would let a dropped term of 1e-4 through:
# they are held to 1e-5 of their own size instead.
COV_RTOL, COV_ATOL = 1e-5, 1e-10


@pytest.fixture(scope="module")
def reference():
    with np.load(REFERENCE) as data:
        return {key: data[key] for key in data.files}


@pytest.fixture(scope="module", params=[3, 5], ids=["K3", "K5"])
def fitted(request, reference):
    model = TaskParameterizedGMM(n_components=request.param)
    settings = {"reg": model.reg, "tol": model.tol, "max_iter": model.max_iter}
    assert {key: reference[key].item() for key in settings} == settings, "the reference used other settings"
    return f"k{request.param}", model.fit(reference["X"], reference["A"], reference["b"])


def test_the_frames_are_the_root_then_turned_contact_poses(reference):
    for A, b in ((reference["A"], reference["b"]), (reference["A_new"], reference["b_new"])):
        np.testing.assert_array_equal(A[:, 0], np.broadcast_to(np.eye(4), A[:, 0].shape))
        np.testing.assert_array_equal(b[:, 0], 0.0)
        headings = frame_poses(A[:, 1:], b[:, 1:])[..., 2]
        # Every demonstration's contact frames turn by over 0.5 rad somewhere: ignoring rotations shows.
        assert np.all(np.abs(headings).max(-1) > 0.5), headings


def test_em_log_likelihoods_and_stop_equal_pbdlibs(reference, fitted):
    key, model = fitted
    expected = reference[f"{key}_log_likelihoods"]
    assert model.n_iter_ == expected.size
    np.testing.assert_allclose(model.log_likelihoods_, expected, rtol=0, atol=ATOL)


def test_priors_means_covariances_equal_pbdlibs(reference, fitted):
    key, model = fitted
    np.testing.assert_allclose(model.priors_, reference[f"{key}_priors"], rtol=0, atol=ATOL)
    np.testing.assert_allclose(model.means_, reference[f"{key}_means"], rtol=0, atol=ATOL)
    np.testing.assert_allclose(
        model.covariances_, reference[f"{key}_covariances"], rtol=COV_RTOL, atol=COV_ATOL
    )


@pytest.mark.parametrize("method", METHODS)
def test_reproductions_for_new_frames_equal_pbdlibs(reference, fitted, method):
    key, model = fitted
    t = reference["X"][0, :, 0]
    mean, cov = model.reproduce(t, reference["A_new"], reference["b_new"], method=method)
    figure = f"{key}_{method.replace('-', '_')}"
    np.testing.assert_allclose(mean, reference[f"{figure}_mean"], rtol=0, atol=ATOL)
    np.testing.assert_allclose(cov, reference[f"{figure}_cov"], rtol=COV_RTOL, atol=COV_ATOL)

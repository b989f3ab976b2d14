"""The mirror maps: a right-arm skill reflected through y = 0 is the left arm's, exactly."""

import numpy as np
import pytest

from icub_drake.learning.mirror import (
    mirror_points,
    mirror_poses,
    mirror_rotations,
    mirror_tp_gmm,
    mirror_trajectories,
)
from icub_drake.learning.synthetic import make_wipe_demos
from icub_drake.learning.task_frames import planar_frame
from icub_drake.learning.tp_gmm import TaskParameterizedGMM


def _frames_from_b(A, b):
    """The planar poses (n_demos, 3 frames, 3) of the task frames (frames 1-3) of A, b."""
    theta = np.arctan2(A[:, 1:, 2, 1], A[:, 1:, 1, 1])
    return np.concatenate([b[:, 1:, 1:3], theta[..., None]], axis=-1)


def test_each_map_reflects_y_and_is_its_own_inverse():
    rng = np.random.default_rng(0)
    p, poses = rng.normal(size=(5, 3)), rng.normal(size=(4, 2, 3))
    np.testing.assert_array_equal(mirror_points(p), p * [1, -1, 1])
    np.testing.assert_array_equal(mirror_poses(poses), poses * [1, -1, -1])
    for f, x in ((mirror_points, p), (mirror_poses, poses), (mirror_trajectories, rng.normal(size=(2, 7, 4)))):
        np.testing.assert_array_equal(f(f(x)), x)
        assert f(x) is not x  # a new array: the caller's stays as it was


def test_mirrored_rotation_is_the_rotation_of_the_mirrored_frame():
    """R(θ) about z mirrors to R(−θ); a frame's axes mirror with their y axis turned back."""
    theta = 0.7
    Rz = lambda a: np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    np.testing.assert_allclose(mirror_rotations(Rz(theta)), Rz(-theta), atol=1e-15)
    R = Rz(0.3) @ np.array([[1, 0, 0], [0, np.cos(1.1), -np.sin(1.1)], [0, np.sin(1.1), np.cos(1.1)]])
    M = mirror_rotations(R)
    np.testing.assert_allclose(M @ M.T, np.eye(3), atol=1e-15)
    assert np.linalg.det(M) == pytest.approx(1.0)
    np.testing.assert_allclose(M[:, 0], R[:, 0] * [1, -1, 1], atol=1e-15)  # x axis: reflected


def test_fitting_mirrored_demonstrations_gives_the_mirrored_model():
    """The model fitted on the reflected demos in their reflected frames is `mirror_tp_gmm` of the
    original, and so are its reproductions for reflected frames."""
    X, A, b = make_wipe_demos(12, random_state=3)
    poses = _frames_from_b(A, b)
    A_m, b_m = planar_frame(mirror_poses(poses))
    A_m = np.concatenate([A[:, :1], A_m], axis=1)
    b_m = np.concatenate([b[:, :1], np.concatenate([b_m[..., :3], b[:, 1:, 3:]], axis=-1)], axis=1)
    model = TaskParameterizedGMM(n_components=4).fit(X, A, b)
    fitted = TaskParameterizedGMM(n_components=4).fit(mirror_trajectories(X), A_m, b_m)
    mirrored = mirror_tp_gmm(model)
    np.testing.assert_allclose(fitted.priors_, mirrored.priors_, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(fitted.means_, mirrored.means_, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(fitted.covariances_, mirrored.covariances_, rtol=1e-9, atol=1e-12)
    t = X[0, :, 0]
    mean, _ = model.reproduce(t, A[0], b[0])
    mean_m, _ = mirrored.reproduce(t, A_m[0], b_m[0])
    np.testing.assert_allclose(mean_m, mean * [1, -1, 1], atol=1e-12)
    assert not np.allclose(mean[:, 1], 0.0, atol=1e-3)  # a path off the axis: the check means something
    np.testing.assert_array_equal(model.means_, TaskParameterizedGMM(n_components=4).fit(X, A, b).means_)  # untouched


@pytest.mark.parametrize("bad, match", [
    (lambda: mirror_points(np.zeros((3, 4))), r"shape \(3, 4\); expected \(\.\.\., 2\) or \(\.\.\., 3\)"),
    (lambda: mirror_poses(np.zeros(2)), r"shape \(2,\); expected \(\.\.\., 3\) as \(x, y, theta\)"),
    (lambda: mirror_rotations(np.eye(2)), r"shape \(2, 2\); expected \(\.\.\., 3, 3\)"),
    (lambda: mirror_trajectories(np.zeros((5, 3))), r"shape \(5, 3\); expected \(\.\.\., n_steps, 4\)"),
    (lambda: mirror_tp_gmm(TaskParameterizedGMM()), r"needs a fitted TP-GMM"),
])
def test_bad_input_is_named(bad, match):
    with pytest.raises(ValueError, match=match):
        bad()

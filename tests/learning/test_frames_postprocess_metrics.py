"""Task frames, the paper's post-processing of a recording, and the error metrics."""

import numpy as np
import pytest

from icub_drake.learning.metrics import frame_errors, trajectory_error, wrap_angle
from icub_drake.learning.postprocess import (
    contact_span, headings, intermediate_index, phase_time, process_recording, resample,
)
from icub_drake.learning.synthetic import make_wipe_recording
from icub_drake.learning.task_frames import frame_poses, planar_frame, root_frame, task_frames


def test_planar_frame_rotates_about_vertical_and_keeps_time():
    A, b = planar_frame(np.array([0.3, -0.1, np.pi / 2]), z=0.05)
    local = np.array([0.7, 0.1, 0.0, 0.02])  # [t, x, y, z] in the frame
    np.testing.assert_allclose(A @ local + b, [0.7, 0.3, 0.0, 0.07], atol=1e-15)


def test_task_frames_vectorised_with_root_first():
    poses = np.random.default_rng(0).uniform(-1, 1, (5, 3, 3))
    A, b = task_frames(poses, z=-0.03)
    assert A.shape == (5, 4, 4, 4) and b.shape == (5, 4, 4)
    np.testing.assert_array_equal(A[:, 0], np.broadcast_to(np.eye(4), (5, 4, 4)))
    np.testing.assert_array_equal(b[:, 0], 0.0)
    np.testing.assert_allclose(b[:, 1:, 3], -0.03)
    np.testing.assert_allclose(frame_poses(A[:, 1:], b[:, 1:]), poses, atol=1e-14)
    A0, b0 = root_frame((2,))
    assert A0.shape == (2, 4, 4) and np.all(b0 == 0)
    with pytest.raises(ValueError, match=r"poses must have shape \(\.\.\., 3\) as \(x, y, theta\); got shape \(4, 2\)"):
        planar_frame(np.zeros((4, 2)))


def _recording():
    # 1 s above the table, contact from sample 10 to 30 (inclusive), then lifted.
    times = np.arange(41) * 0.05
    x = np.linspace(0.0, 0.4, 41)
    z = np.full(41, 0.10)
    z[10:31] = 0.003
    return times, np.column_stack([x, 2 * x, z])


def test_contact_span_from_height():
    _, positions = _recording()
    assert contact_span(positions, table_height=0.0, tolerance=0.005) == (10, 30)
    # 3 mm above the table is not contact with a 2 mm tolerance.
    with pytest.raises(ValueError, match=r"no contact found: the lowest height is 0.003, expected at least one sample within tolerance=0.002"):
        contact_span(positions, table_height=0.0, tolerance=0.002)


def test_process_recording_frames_and_resampling():
    times, positions = _recording()
    X, poses = process_recording(times, positions, table_height=0.0, n_steps=200)
    assert X.shape == (200, 4)
    np.testing.assert_allclose(X[:, 0], phase_time(200))
    np.testing.assert_allclose(X[[0, -1], 1], [0.1, 0.3])  # x at contact start (sample 10) and end (30)
    np.testing.assert_allclose(np.diff(X[:, 1]), 0.2 / 199)  # equal time steps on a uniform motion
    mid = intermediate_index(200)
    assert mid == 99
    np.testing.assert_allclose(poses[:, :2], [[0.1, 0.2], X[mid, 1:3], [0.3, 0.6]])
    np.testing.assert_allclose(poses[:, 2], np.arctan2(2, 1))  # direction to the next point


def test_headings_last_point_uses_previous_step():
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    np.testing.assert_allclose(headings(pts), [0.0, np.pi / 2, np.pi / 2])


def test_resample_rejects_time_going_back():
    with pytest.raises(ValueError, match="times must be strictly increasing"):
        resample(np.array([0.0, 1.0, 1.0]), np.zeros((3, 3)))


def test_synthetic_recording_is_found_in_contact():
    times, positions = make_wipe_recording(np.random.default_rng(2))
    start, end = contact_span(positions)
    assert start == 50 and positions[start - 1, 2] > 0.02  # after the 0.5 s approach
    assert positions[end + 1, 2] > 0.02


def test_trajectory_error_is_mean_euclidean_distance():
    a = np.zeros((2, 4, 3))
    b = a.copy()
    b[0, :, 0] = [3.0, 0.0, 0.0, 1.0]
    b[1, :, 1] = 0.5
    np.testing.assert_allclose(trajectory_error(b, a), [1.0, 0.5])
    with pytest.raises(ValueError, match=r"same shape .*got \(2, 4, 3\) and \(2, 3, 3\)"):
        trajectory_error(a, a[:, :3])


def test_wrap_angle_half_open_interval():
    np.testing.assert_allclose(wrap_angle([np.pi, -np.pi, 3 * np.pi, 0.5, -4.0]), [np.pi, np.pi, np.pi, 0.5, 2 * np.pi - 4.0])


def test_frame_errors_positions_and_wrapped_angles():
    true = np.array([[0.0, 0.0, 3.1], [1.0, 1.0, 0.0], [0.0, 0.0, -1.0]])
    pred = np.array([[0.03, 0.04, -3.1], [1.0, 1.0, 0.2], [0.0, 0.0, 1.0]])
    position, angle = frame_errors(pred, true)
    np.testing.assert_allclose(position, [0.05, 0.0, 0.0])
    np.testing.assert_allclose(angle, [2 * np.pi - 6.2, 0.2, 2.0])

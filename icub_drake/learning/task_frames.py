"""Task frames of this project: planar poses on the table as TP-GMM frames for data ``[t, x, y, z]``.

The paper's model has 4 frames: the robot root frame and the initial, intermediate and final contact
poses, each a position on the table and a heading (rotation about the vertical). A frame maps local
coordinates to global ones, ``xi = A xi_local + b``; time passes through unchanged, so ``A``'s time row
and column are ``e_0`` and ``b[0] = 0``.
"""

from __future__ import annotations

import numpy as np

from ._validation import as_array

N_DIMS = 4  # [t, x, y, z]


def planar_frame(poses, z=0.0) -> tuple[np.ndarray, np.ndarray]:
    """Frames at planar poses.

    poses (..., 3) as (x, y, theta) (theta in radians about +z, from +x); z: the frames' height (scalar
    or broadcastable to poses[..., 0]) -> A (..., 4, 4), b (..., 4).
    """
    poses = as_array(poses, "poses", range(1, 8), "(..., 3) as (x, y, theta)")
    if poses.shape[-1] != 3:
        raise ValueError(f"poses must have shape (..., 3) as (x, y, theta); got shape {poses.shape}")
    lead = poses.shape[:-1]
    cos, sin = np.cos(poses[..., 2]), np.sin(poses[..., 2])
    A = np.zeros(lead + (N_DIMS, N_DIMS))
    A[..., 0, 0] = 1.0
    A[..., 1, 1], A[..., 1, 2] = cos, -sin
    A[..., 2, 1], A[..., 2, 2] = sin, cos
    A[..., 3, 3] = 1.0
    b = np.zeros(lead + (N_DIMS,))
    b[..., 1], b[..., 2] = poses[..., 0], poses[..., 1]
    b[..., 3] = np.broadcast_to(np.asarray(z, dtype=float), lead)
    return A, b


def root_frame(lead_shape=()) -> tuple[np.ndarray, np.ndarray]:
    """The robot root frame (identity) for data [t, x, y, z]: A (*lead_shape, 4, 4), b (*lead_shape, 4)."""
    lead_shape = tuple(lead_shape)
    return np.broadcast_to(np.eye(N_DIMS), lead_shape + (N_DIMS, N_DIMS)).copy(), np.zeros(lead_shape + (N_DIMS,))


def task_frames(poses, z=0.0, include_root=True) -> tuple[np.ndarray, np.ndarray]:
    """The model's frames from the per-demo contact poses.

    poses (n_demos, n_poses, 3) (or (n_poses, 3) for one set); z: table height.
    -> A (n_demos, n_frames, 4, 4), b (n_demos, n_frames, 4) with n_frames = n_poses + 1 when the root
    frame is included; it comes first (frame 0), then the poses in order.
    """
    poses = as_array(poses, "poses", (2, 3), "(n_demos, n_poses, 3) or (n_poses, 3)")
    A, b = planar_frame(poses, z=z)
    if not include_root:
        return A, b
    A0, b0 = root_frame(poses.shape[:-2] + (1,))
    return np.concatenate([A0, A], axis=-3), np.concatenate([b0, b], axis=-2)


def frame_poses(A, b) -> np.ndarray:
    """Inverse of :func:`planar_frame`: A (..., 4, 4), b (..., 4) -> poses (..., 3) as (x, y, theta)."""
    A = np.asarray(A, dtype=float)
    b = np.asarray(b, dtype=float)
    return np.stack([b[..., 1], b[..., 2], np.arctan2(A[..., 2, 1], A[..., 1, 1])], -1)

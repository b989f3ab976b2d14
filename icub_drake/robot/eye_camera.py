"""The right-eye camera of the Lisbon iCub: where iKin's v2 eye chain puts it, and its calibration.

The iCub models of `icub-models` carry no eye joints or cameras, so the camera pose is computed from the
iKin ``iCubEye("right_v2")`` Denavit–Hartenberg chain (head v2.0, the Lisbon head) and the camera is
attached to the robot root. iKin's eye frame already follows Drake's camera convention (z optical axis,
x image right, y image down), so no axis swap is needed.

Pure numpy: the station turns the 4×4 pose into a `RigidTransform`.
"""

from __future__ import annotations

import numpy as np

# iKin standard DH rows (a, d, alpha, offset) of torso + right eye v2; joint order:
# torso_pitch, torso_roll, torso_yaw, neck_pitch, neck_roll, neck_yaw, eyes_tilt, right eye pan.
_DEG = np.pi / 180.0
RIGHT_EYE_V2_DH = np.array(
    [
        [0.032, 0.0, np.pi / 2, 0.0],
        [0.0, -0.0055, np.pi / 2, -np.pi / 2],
        [0.0, -0.2233, -np.pi / 2, -np.pi / 2],
        [0.0095, 0.0, np.pi / 2, np.pi / 2],
        [0.0, 0.0, -np.pi / 2, -np.pi / 2],
        [-0.0509, 0.08205, -np.pi / 2, np.pi / 2],
        [0.0, 0.034, -np.pi / 2, 0.0],
        [0.0, 0.0, np.pi / 2, -np.pi / 2],
    ]
)
# iKin's H0: the chain's base expressed in the root frame (x backward, y right, z up).
IKIN_H0 = np.array([[0.0, -1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0], [1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]])


def dh_transform(a: float, d: float, alpha: float, theta: float) -> np.ndarray:
    """H = Rz(theta) · Tz(d) · Tx(a) · Rx(alpha), the standard DH link transform, shape (4, 4)."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0.0, sa, ca, d],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def dh_chain(table: np.ndarray, q: np.ndarray, h0: np.ndarray = IKIN_H0) -> np.ndarray:
    """Pose of the chain's last frame in the root frame, shape (4, 4).

    table: (n_links, 4) rows of (a, d, alpha, offset); q: (n_links,) joint angles in radians.
    """
    q = np.asarray(q, dtype=float)
    if q.shape != (len(table),):
        raise ValueError(f"q has shape {q.shape}; expected ({len(table)},) joint angles")
    h = h0.copy()
    for (a, d, alpha, offset), qi in zip(table, q):
        h = h @ dh_transform(a, d, alpha, qi + offset)
    return h


def right_eye_pose(
    torso_deg: tuple[float, float, float],
    neck_deg: tuple[float, float, float],
    eyes_tilt_deg: float,
    eyes_version_deg: float = 0.0,
    eyes_vergence_deg: float = 0.0,
    forward_offset: float = 0.0,
) -> np.ndarray:
    """X_root_camera (4, 4) of the right eye; angles in degrees as the iCub reports them.

    torso_deg: (pitch, roll, yaw); neck_deg: (pitch, roll, yaw). The right eye's pan is
    version − vergence/2 (iKin). `forward_offset` moves the optical centre along the optical axis,
    out of the head's visual mesh, which would otherwise hide the scene.
    """
    pan = eyes_version_deg - eyes_vergence_deg / 2.0
    q = np.array([*torso_deg, *neck_deg, eyes_tilt_deg, pan], dtype=float) * _DEG
    x = dh_chain(RIGHT_EYE_V2_DH, q)
    x[:3, 3] += forward_offset * x[:3, 2]
    return x


def eye_pose(scenario) -> np.ndarray:
    """X_root_camera (4, 4) of a scenario's right eye, from its torso, neck and eye angles (`right_eye_pose`)."""
    fixed, cam = scenario.fixed_joints_deg, scenario.camera
    torso = tuple(fixed.get(f"torso_{j}", 0.0) for j in ("pitch", "roll", "yaw"))
    neck = tuple(fixed.get(f"neck_{j}", 0.0) for j in ("pitch", "roll", "yaw"))
    return right_eye_pose(torso, neck, cam.eyes_tilt_deg, cam.eyes_version_deg, cam.eyes_vergence_deg, cam.forward_offset)


def distortion_maps(
    width: int, height: int, fx: float, fy: float, cx: float, cy: float, k1: float, k2: float, margin: int
) -> tuple[np.ndarray, np.ndarray]:
    """Lookup maps for `cv2.remap` from an undistorted render to the distorted camera image.

    The undistorted pinhole render shares (fx, fy) but is `margin` pixels larger on every side
    (principal point shifted by `margin`), because barrel distortion (k1 < 0) pulls a wider field of
    view into the image. Returns (map_x, map_y), each (height, width) float32: for every distorted pixel,
    where to sample the render.
    """
    u, v = np.meshgrid(np.arange(width, dtype=np.float64), np.arange(height, dtype=np.float64))
    xu, yu = undistort(u, v, fx, fy, cx, cy, k1, k2)
    map_x = (xu * fx + cx + margin).astype(np.float32)
    map_y = (yu * fy + cy + margin).astype(np.float32)
    return map_x, map_y


def undistort(u: np.ndarray, v: np.ndarray, fx: float, fy: float, cx: float, cy: float, k1: float = 0.0,
              k2: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Normalised pinhole coordinates (x_u, y_u), each shaped as u, of distorted pixels (u, v): `project`
    inverted. Solves r_d = r_u (1 + k1 r_u² + k2 r_u⁴) by fixed-point iteration (it converges for the
    iCub's coefficients, whose distortion is monotonic over the image)."""
    xd, yd = (np.asarray(u, float) - cx) / fx, (np.asarray(v, float) - cy) / fy
    xu, yu = xd.copy(), yd.copy()
    for _ in range(50):
        r2 = xu * xu + yu * yu
        factor = 1.0 + k1 * r2 + k2 * r2 * r2
        xu, yu = xd / factor, yd / factor
    return xu, yu


def required_margin(width: int, height: int, fx: float, fy: float, cx: float, cy: float, k1: float, k2: float) -> int:
    """The smallest render margin (pixels) that covers every distorted pixel, plus two for bilinear lookups."""
    map_x, map_y = distortion_maps(width, height, fx, fy, cx, cy, k1, k2, margin=0)
    need = max(-map_x.min(), -map_y.min(), map_x.max() - (width - 1), map_y.max() - (height - 1), 0.0)
    return int(np.ceil(need)) + 2


def project(p_C: np.ndarray, fx: float, fy: float, cx: float, cy: float, k1: float = 0.0, k2: float = 0.0) -> np.ndarray:
    """Pixel coordinates (n, 2) of points p_C (n, 3) given in the camera frame, distortion applied.

    Follows OpenCV's radial model: x_d = x_u (1 + k1 r² + k2 r⁴). Points behind the camera get NaN.
    """
    p_C = np.atleast_2d(np.asarray(p_C, dtype=float))
    if p_C.shape[-1] != 3:
        raise ValueError(f"p_C has shape {p_C.shape}; expected (n, 3) points in the camera frame")
    z = p_C[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        x, y = p_C[:, 0] / z, p_C[:, 1] / z
    r2 = x * x + y * y
    factor = 1.0 + k1 * r2 + k2 * r2 * r2
    uv = np.stack([fx * x * factor + cx, fy * y * factor + cy], axis=1)
    uv[z <= 0] = np.nan
    return uv

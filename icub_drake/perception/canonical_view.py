"""`CanonicalView`: the right-eye image of any head pose and table height, as the reference pose would see it.

The paper proposes a homography to carry its networks to other table heights and robot poses. The head
pose is known (the neck and eye angles are the scenario's, fixed while the robot looks) and so is the
table top's height, so every pixel of the table can be moved to where the reference camera — the
default scenario's head, looking at the table at the default height — would see the same table point
(x, y). A network trained on the reference view then reads the real (x, y) of the dirt: the frames stay
on the real table plane, wherever it is.

With the lens's radial distortion the map is not one 3×3 homography but a per-pixel lookup: undistort
the reference pixel, cast its ray onto the reference table plane, lift the point (x, y) to the real
table top, project it through the real camera and distort it again. Pixels whose ray misses the table
(the background above it) are carried by the rotation alone (the plane at infinity). Whatever stands
above the table — the bin's rim, a cup — is moved as if it lay on the top, so it lands a little off;
the crop the network reads is the table.

An arm's view (``CanonicalView.of(scenario, side=...)``) serves a station where both arms work: the
right arm's is the reference view of the table's right half (y ≥ 0), the left arm's is the same view of
the left half mirrored through y = 0, so that a network trained on the right arm's side reads the left
side as if it were the right (the arms are mirror images). In both, the other arm's half (y < 0 in the
reference's table coordinates) is painted the median colour of the table pixels kept, so that the other
half's dirt is not read.

Pure numpy and OpenCV (no torch, no pydrake): ``CanonicalView.of(scenario)(image)``.
"""

from __future__ import annotations

import cv2
import numpy as np

from icub_drake.learning.mirror import mirror_points
from icub_drake.robot.eye_camera import eye_pose, project, undistort

# A ray that meets the table plane farther than this (m) is taken as seen at infinity.
FAR_M = 3.0


class CanonicalView:
    """image (H, W, 3) uint8 of a camera at X_WC over a table top at height `table_z` -> the image (H, W, 3)
    the reference camera at X_WC_ref would see of the same table top at `table_z_ref`.

    cam: the `CameraConfig` both share (size, focal lengths, principal point, distortion). X_WC, X_WC_ref:
    (4, 4) camera poses in the root frame (z optical axis, x right, y down); heights in m. `identity` is
    True when the two views are the same: the image is then returned as it is, bit for bit. `mirror`:
    the reference's table point (x, y) shows the real (x, −y); `half`: only the reference's y ≥ 0 is kept,
    the rest of the table painted over (an arm's view).
    """

    def __init__(self, cam, X_WC: np.ndarray, table_z: float, X_WC_ref: np.ndarray, table_z_ref: float,
                 mirror: bool = False, half: bool = False):
        X_WC, X_WC_ref = np.asarray(X_WC, float), np.asarray(X_WC_ref, float)
        for name, X in (("X_WC", X_WC), ("X_WC_ref", X_WC_ref)):
            if X.shape != (4, 4) or not np.isfinite(X).all():
                raise ValueError(f"{name} has shape {X.shape}; expected a finite (4, 4) pose")
        self.shape = (cam.height, cam.width, 3)
        self.identity = bool(np.allclose(X_WC, X_WC_ref, atol=1e-12) and abs(table_z - table_z_ref) < 1e-12
                             and not mirror and not half)
        self.map_x = self.map_y = self.other_half = self.kept_table = None
        if self.identity:
            return
        k1, k2 = (cam.k1, cam.k2) if cam.distortion else (0.0, 0.0)
        u, v = np.meshgrid(np.arange(cam.width, dtype=float), np.arange(cam.height, dtype=float))
        xu, yu = undistort(u, v, cam.fx, cam.fy, cam.cx, cam.cy, k1, k2)
        ray = np.stack([xu, yu, np.ones_like(xu)], -1) @ X_WC_ref[:3, :3].T  # (H, W, 3) in the root frame
        origin = X_WC_ref[:3, 3]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (table_z_ref - origin[2]) / ray[..., 2]
        on_table = (t > 0) & (t * np.linalg.norm(ray, axis=-1) < FAR_M)
        point = origin + np.where(on_table[..., None], t[..., None], 0.0) * ray
        if half:
            self.other_half = on_table & (point[..., 1] < 0)
            self.kept_table = on_table & ~self.other_half
            if not self.kept_table.any():
                raise ValueError("the reference view sees no table at y >= 0: an arm's view keeps nothing to read")
        point[..., 2] = table_z  # the same (x, y) on the real table top
        if mirror:
            point, ray = mirror_points(point), mirror_points(ray)
        R_CW, p_WC = X_WC[:3, :3].T, X_WC[:3, 3]
        p_C = np.where(on_table[..., None], (point - p_WC) @ R_CW.T, ray @ R_CW.T)
        uv = project(p_C.reshape(-1, 3), cam.fx, cam.fy, cam.cx, cam.cy, k1, k2).reshape(*p_C.shape[:2], 2)
        uv[~np.isfinite(uv)] = -1.0  # behind the real camera: the nearest border pixel
        self.map_x, self.map_y = uv[..., 0].astype(np.float32), uv[..., 1].astype(np.float32)

    @classmethod
    def of(cls, scenario, reference=None, side: str | None = None) -> "CanonicalView":
        """The view that carries `scenario`'s eye image to `reference`'s (default: the default scenario):
        of the whole image (`side` None), or arm `side`'s view ("right": the right half; "left": the
        left half, mirrored)."""
        from icub_drake.config import Scenario

        if side not in (None, "right", "left"):
            raise ValueError(f"side = {side!r}; expected None (the whole view), 'right' or 'left'")
        reference = Scenario() if reference is None else reference
        return cls(scenario.camera, eye_pose(scenario), float(scenario.table.xyz[2]), eye_pose(reference),
                   float(reference.table.xyz[2]), mirror=side == "left", half=side is not None)

    def __call__(self, image: np.ndarray) -> np.ndarray:
        image = np.asarray(image)
        if image.shape != self.shape or image.dtype != np.uint8:
            raise ValueError(f"image has shape {image.shape} and dtype {image.dtype}; expected {self.shape} uint8 RGB")
        if self.identity:
            return image
        out = cv2.remap(image, self.map_x, self.map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
        if self.other_half is not None:
            # The median of the kept table: its colour, which the sparse dirt on it does not move.
            out[self.other_half] = np.median(out[self.kept_table], axis=0).astype(np.uint8)
        return out


def canonical_images(dataset, images: np.ndarray) -> np.ndarray:
    """images (N, H, W, 3) uint8 of the `icub-drake demos` folder `dataset`, in its index order, each
    carried to the default scenario's view (`CanonicalView`) from the pose and height it was seen at. A
    data set of one view only is returned as it is, and so is a whole-table set (``"view": "arm"`` in its
    manifest), whose images are already their arms' views."""
    import json
    from pathlib import Path

    from icub_drake.appearance import recorded_scene
    from icub_drake.config import load_scenario
    from icub_drake.demonstrations.dataset import load_dataset

    records = load_dataset(dataset)
    if len(records) != len(images):
        raise ValueError(f"{dataset}: {len(records)} demonstrations for {len(images)} images; expected one each")
    manifest = json.loads((Path(dataset) / "manifest.json").read_text())
    if manifest.get("view") == "arm":
        return images
    base = load_scenario(manifest.get("scenario", "default"))
    views: dict[tuple | None, CanonicalView] = {}
    out = images
    for i, record in enumerate(records):
        scene = record.get("scene")
        key = None if scene is None else (*(scene[k] for k in ("neck_pitch_deg", "neck_yaw_deg", "eyes_tilt_deg", "table_z_m")),
                                          scene.get("torso_pitch_deg"))
        if key not in views:
            views[key] = CanonicalView.of(recorded_scene(base, scene))
        if not views[key].identity:
            out = images.copy() if out is images else out
            out[i] = views[key](images[i])
    return out

"""Fig. 5-style overlays: a demonstration's frames and trajectory drawn on its initial image.

Frames are circles (red initial, green intermediate, blue final) with a short tick along their heading;
the demonstrated 200-point contact trajectory is a line. Table points are projected through the right
eye's model: X_WC from the scenario and the Lisbon calibration with its radial distortion.
"""

from __future__ import annotations

import numpy as np

from icub_drake.robot.eye_camera import project

FRAME_COLORS = ((255, 0, 0), (0, 200, 0), (0, 0, 255))  # RGB: initial, intermediate, final
TICK = 0.02  # m, length of the heading tick on the table


def table_to_pixels(points_W, scenario, X_WC=None) -> np.ndarray:
    """Pixels (n, 2) of root-frame points (n, 3) (or (n, 2) on the table plane) in the right-eye image."""
    from icub_drake.station import camera_pose

    p = np.atleast_2d(np.asarray(points_W, float))
    if p.shape[1] == 2:
        p = np.column_stack([p, np.full(len(p), scenario.table.xyz[2])])
    X = (camera_pose(scenario) if X_WC is None else X_WC).inverse().GetAsMatrix4()
    p_C = p @ X[:3, :3].T + X[:3, 3]
    c = scenario.camera
    k1, k2 = (c.k1, c.k2) if c.distortion else (0.0, 0.0)
    return project(p_C, c.fx, c.fy, c.cx, c.cy, k1, k2)


def draw_overlay(image, frames, trajectory, scenario, *, radius: int = 5, thickness: int = 1) -> np.ndarray:
    """A copy of image (H, W, 3) uint8 with frames (3, 3) (x, y, θ) and trajectory (n, 2 or 3) drawn."""
    import cv2

    out = np.ascontiguousarray(np.asarray(image, np.uint8).copy())
    frames = np.asarray(frames, float)
    if frames.shape != (3, 3):
        raise ValueError(f"frames has shape {frames.shape}; expected (3, 3) as (x, y, theta)")
    traj = np.asarray(trajectory, float)
    z = scenario.table.xyz[2]
    uv = table_to_pixels(np.column_stack([traj[:, 0], traj[:, 1], np.full(len(traj), z)]), scenario)
    pts = np.round(uv[np.all(np.isfinite(uv), axis=1)] * 16).astype(np.int32).reshape(-1, 1, 2)
    cv2.polylines(out, [pts], False, (255, 255, 0), thickness, cv2.LINE_AA, shift=4)
    for (x, y, th), color in zip(frames, FRAME_COLORS):
        a, b = table_to_pixels([[x, y], [x + TICK * np.cos(th), y + TICK * np.sin(th)]], scenario)
        ca, cb = tuple(int(v) for v in np.round(a)), tuple(int(v) for v in np.round(b))
        cv2.circle(out, ca, radius, color, thickness + 1, cv2.LINE_AA)
        cv2.line(out, ca, cb, color, thickness + 1, cv2.LINE_AA)
    return out


def overlay_demo(dataset_dir, index: int, scale: int = 2) -> np.ndarray:
    """The overlay of demo `index` of a dataset, upscaled `scale` times for viewing (notebooks)."""
    import cv2

    from icub_drake.config import load_scenario
    from icub_drake.demonstrations.dataset import load_dataset

    records = load_dataset(dataset_dir, require_complete=False)
    match = [r for r in records if r["index"] == index]
    if not match:
        raise ValueError(f"demo index {index} not found (or not done) in {dataset_dir}; {len(records)} demos done")
    rec = match[0]
    import json
    from pathlib import Path

    manifest = json.loads((Path(dataset_dir) / "manifest.json").read_text())
    # A whole-table set's images are arm views, seen as the default scenario's head sees the right side.
    scenario = load_scenario("default" if manifest.get("view") == "arm" else manifest["scenario"])
    image = cv2.cvtColor(cv2.imread(str(rec["folder"] / "image.png")), cv2.COLOR_BGR2RGB)
    if scale > 1:
        image = cv2.resize(image, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)
        scenario.camera.fx *= scale
        scenario.camera.fy *= scale
        scenario.camera.cx = (scenario.camera.cx + 0.5) * scale - 0.5
        scenario.camera.cy = (scenario.camera.cy + 0.5) * scale - 0.5
    traj = np.asarray(rec["trajectory"])[:, 1:]
    return draw_overlay(image, rec["frames"], traj, scenario, radius=4 * scale, thickness=max(1, scale // 2))

"""Which head pose shows the whole table that two arms clean, as large as it fits in the right eye's image.

A grid search over neck pitch and yaw, eye tilt and version (the iCub's ranges), with the torso at zero:
every point of the rectangle RECT (both arms' flat-sponge reach, x in [-0.29, -0.15], y in [-0.27, 0.27];
x to -0.14 and y to +-0.30 fit no pose) must project at least MARGIN pixels inside the 320 x 240 image,
through the Lisbon calibration and its lens distortion, with the table's front edge below row LOW_EDGE
(higher in the image, the eye sees the robot's legs under the table). Among those poses the one whose
image of the rectangle is largest (in pixels: the network's resolution on the table) wins: neck pitch
-32.5, yaw 8, eyes' tilt -27.5, version 5, models/scenarios/both_arms.yaml. That no part of the robot is
in view there is checked by rendering (tests/test_two_arms.py). Pure numpy; prints the ten best.

    .venv/bin/python experiments/whole_table/gaze.py
"""

from __future__ import annotations

import itertools

import numpy as np

from icub_drake.config import load_scenario
from icub_drake.robot.eye_camera import project, right_eye_pose

RECT_X = (-0.29, -0.15)
RECT_Y = (-0.27, 0.27)
MARGIN = 8  # px
LOW_EDGE = 215  # px: the lowest row of the rectangle (its front edge) lies below this


def projected(scenario, neck_pitch, neck_yaw, tilt, version, n=25):
    cam = scenario.camera
    X = right_eye_pose((0.0, 0.0, 0.0), (neck_pitch, 0.0, neck_yaw), tilt, version, 0.0, cam.forward_offset)
    xs, ys = np.meshgrid(np.linspace(*RECT_X, n), np.linspace(*RECT_Y, n))
    p = np.stack([xs.ravel(), ys.ravel(), np.full(xs.size, scenario.table.xyz[2]), np.ones(xs.size)], 1)
    p_C = (np.linalg.inv(X) @ p.T).T[:, :3]
    return project(p_C, cam.fx, cam.fy, cam.cx, cam.cy, cam.k1, cam.k2).reshape(n, n, 2)


def area(uv):
    """Pixels covered by the projected grid (sum of its quads' areas)."""
    a, b, c = uv[:-1, :-1], uv[1:, :-1], uv[:-1, 1:]
    d1, d2 = b - a, c - a
    return float(np.abs(d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]).sum())


def main(argv=None):
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--margin", type=float, default=MARGIN, help=f"px the rectangle keeps inside the image (default {MARGIN})")
    parser.add_argument("--low-edge", type=float, default=LOW_EDGE,
                        help=f"the row the table's front edge must lie below (default {LOW_EDGE})")
    args = parser.parse_args(argv)
    scenario = load_scenario()
    cam = scenario.camera
    rows = []
    for pitch, yaw, tilt, version in itertools.product(np.arange(-40, -9, 2.5), np.arange(-12, 12.1, 2), np.arange(-35, 0.1, 2.5),
                                                      np.arange(-10, 10.1, 2.5)):
        uv = projected(scenario, pitch, yaw, tilt, version)
        if not np.isfinite(uv).all():
            continue
        m = args.margin
        inside = (uv[..., 0].min() >= m and uv[..., 0].max() <= cam.width - m
                  and uv[..., 1].min() >= m and uv[..., 1].max() <= cam.height - m)
        if inside and uv[..., 1].max() > args.low_edge:
            rows.append((area(uv), pitch, yaw, tilt, version, uv[..., 1].min(), uv[..., 1].max()))
    rows.sort(reverse=True)
    print(f"{len(rows)} poses show the whole rectangle x in {RECT_X}, y in {RECT_Y} with {args.margin:g} px to spare "
          f"and its front edge below row {args.low_edge:g}")
    print("area px | neck pitch | neck yaw | eyes tilt | version | rows v")
    for a, p, y, t, v, v0, v1 in rows[:10]:
        print(f"{a:7.0f} | {p:6.1f} | {y:5.1f} | {t:6.1f} | {v:5.1f} | {v0:.0f}-{v1:.0f}")
    uv = projected(scenario, -35.0, -10.0, cam.eyes_tilt_deg, 0.0)
    print(f"today's gaze (-35, -10, -28, 0): area {area(uv):.0f} px, u {uv[..., 0].min():.0f}..{uv[..., 0].max():.0f}, "
          f"v {uv[..., 1].min():.0f}..{uv[..., 1].max():.0f}")


if __name__ == "__main__":
    main()

"""The canonical view at work: a turned head over a lower table, as the camera sees it and as the network reads it.

    .venv/bin/python docs/figures/make_canonical_view_figure.py [--seed 100] [--out docs/figures/canonical_view.png]

For a wipe and a sweep table (dirt drawn from `seed`), three images of the right eye, each with the
shipped network's frames drawn where they lie on the table (red initial, green intermediate, blue final):
the default head; the head at the corner of the randomised ranges (neck pitch +3°, yaw −3°, eyes +2°)
over a table 3 cm lower, read as the camera gave it; the same image carried to the default head's view
(`CanonicalView`) and read there. The dirt's own centroid is the white cross.
"""

from __future__ import annotations

import argparse

import numpy as np


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=100, help="seed of the dirt (default: 100)")
    parser.add_argument("--out", default="docs/figures/canonical_view.png",
                        help="the picture (default: docs/figures/canonical_view.png)")
    args = parser.parse_args(argv)
    import cv2

    from icub_drake.appearance import moved
    from icub_drake.config import DEFAULT_CHECKPOINT, load_scenario
    from icub_drake.demonstrations.overlay import table_to_pixels
    from icub_drake.dirt.sampling import episode_dirt
    from icub_drake.eye_view import EyeView
    from icub_drake.io import write_png
    from icub_drake.perception.canonical_view import CanonicalView
    from icub_drake.perception.estimator import load_estimator

    base = load_scenario("default")
    turned = moved(base, neck_pitch_deg=3.0, neck_yaw_deg=-3.0, eyes_tilt_deg=2.0, table_dz_m=-0.03)
    network, view = load_estimator(DEFAULT_CHECKPOINT), CanonicalView.of(turned)

    def tile(image, scene, label, frames, dirt_xy):
        out = np.ascontiguousarray(cv2.resize(image, (640, 480), interpolation=cv2.INTER_NEAREST))
        for xy, colour in zip(frames[:, :2], ((230, 40, 40), (40, 200, 40), (40, 80, 240))):
            (u, v), = table_to_pixels(xy[None], scene) * 2
            cv2.circle(out, (int(round(u)), int(round(v))), 9, colour, 3, cv2.LINE_AA)
        (u, v), = table_to_pixels(dirt_xy[None], scene) * 2
        cv2.drawMarker(out, (int(round(u)), int(round(v))), (255, 255, 255), cv2.MARKER_CROSS, 22, 3)
        cv2.rectangle(out, (0, 0), (14 + 9 * len(label), 26), (255, 255, 255), -1)
        cv2.putText(out, label, (6, 19), cv2.FONT_HERSHEY_SIMPLEX, 0.55, (0, 0, 0), 1, cv2.LINE_AA)
        return out

    rows = []
    for task in ("wipe", "sweep"):
        spec = episode_dirt(task, seed=args.seed)
        pool = 0 if spec.lentils is None else len(spec.lentils)
        dirt = spec.lentils if task == "sweep" else np.concatenate(spec.scribble.strokes)
        centroid = dirt[:, :2].mean(0)
        default, camera = EyeView(base, lentil_pool=pool).render(spec), EyeView(turned, lentil_pool=pool).render(spec)
        canonical = view(camera)
        rows.append(np.hstack([
            tile(default, base, "default head", network(default)[1], centroid),
            tile(camera, turned, "head turned, table 3 cm lower: as the camera sees it", network(camera)[1], centroid),
            tile(canonical, base, "the same image in the canonical view", network(canonical)[1], centroid)]))
    write_png(args.out, np.vstack(rows))
    print(f"wrote {args.out} (`.venv/bin/python docs/figures/make_canonical_view_figure.py --seed {args.seed}`)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

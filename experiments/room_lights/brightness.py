"""How bright the plain table looks to the right eye under drawn room lights, against the default headlight.

Renders the scenario's clean white table (the arms at home, `EyeView`) under VTK's default headlight and
under the lights that `--appearance room` draws for episode seeds 0 … count − 1 (`appearance.episode_scene`,
the campaigns' own stream), and prints per render the lights drawn and the table's luma (0.299 R + 0.587 G
+ 0.114 B) over the top the arms clean (projected through the eye's model): its median, its 5th and 95th
percentiles and the share of pixels with a channel at 255; then the medians' range against the default's.
With `--images DIR` it also writes, for the `--pictures` seeds, the plain table and a tight lentil
cluster (tests/data/layouts/tight_cluster.json) on the cloth texture under those lights, as PNGs.

    .venv/bin/python experiments/room_lights/brightness.py --scenario default --count 40
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

from icub_drake.appearance import episode_scene
from icub_drake.clean_table import REGION, CleanTableCheck
from icub_drake.config import load_scenario
from icub_drake.dirt.spec import Workspace, load_dirt_spec
from icub_drake.eye_view import EyeView

WHOLE_TABLE = Workspace(x=(-0.29, -0.155), y=(-0.27, 0.27))  # both arms' reach, short of the bin's edge
LUMA = np.array([0.299, 0.587, 0.114])
CLUSTER = Path(__file__).resolve().parents[2] / "tests/data/layouts/tight_cluster.json"


def table_mask(scenario) -> np.ndarray:
    """(240, 320) bool: the table top the scenario's arms clean, in the right eye's image."""
    return CleanTableCheck(scenario, WHOLE_TABLE if "left" in scenario.arms else REGION).mask


def luma_stats(image: np.ndarray, mask: np.ndarray) -> dict:
    """The median, 5th and 95th percentiles of the luma of `image`'s `mask` pixels, and the share of them clipped."""
    luma = image[mask].astype(float) @ LUMA
    p5, median, p95 = np.percentile(luma, [5, 50, 95])
    return {"median": float(median), "p5": float(p5), "p95": float(p95),
            "clipped": float((image[mask] >= 255).any(-1).mean())}


def describe(lights) -> str:
    words = []
    for light in lights:
        if light.type == "point":
            where = f"lamp at {np.round(light.position, 2).tolist()}"
        else:
            where = f"from {np.round(-np.asarray(light.direction), 2).tolist()}"
        words.append(f"{where} ×{light.intensity:.2f} rgb {np.round(light.color, 2).tolist()}")
    return "; ".join(words)


def main(argv=None):
    import cv2

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="default", help="scenario name or YAML path (default: default)")
    parser.add_argument("--count", type=int, default=40, help="drawn light sets (default 40)")
    parser.add_argument("--images", type=Path, help="folder to write PNGs into")
    parser.add_argument("--pictures", default="0,1,2,3,4,5", help="the seeds whose images are written, comma-separated (default 0-5)")
    args = parser.parse_args(argv)
    pictures = {int(word) for word in args.pictures.split(",") if word.strip()}
    scenario = load_scenario(args.scenario)
    mask = table_mask(scenario)
    if args.images:
        args.images.mkdir(parents=True, exist_ok=True)
    cluster = load_dirt_spec(CLUSTER)

    def render(scene, name, seed=None):
        image = EyeView(scene, lentil_pool=0).render(None)
        if args.images and (seed is None or seed in pictures):
            cv2.imwrite(str(args.images / f"{name}.png"), cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
            cloth = dataclasses.replace(scene, appearance=dataclasses.replace(scene.appearance, table_texture="cloth"))
            lentils = EyeView(cloth, lentil_pool=len(cluster.lentils)).render(cluster)
            cv2.imwrite(str(args.images / f"{name}_cloth_lentils.png"), cv2.cvtColor(lentils, cv2.COLOR_RGB2BGR))
        return image

    default = luma_stats(render(scenario, "default"), mask)
    print(f"default headlight: median {default['median']:.1f} p5 {default['p5']:.1f} p95 {default['p95']:.1f} "
          f"clipped {default['clipped']:.3f}")
    medians, darkest, clipped = [], [], []
    for seed in range(args.count):
        scene = episode_scene(scenario, "room", seed)
        s = luma_stats(render(scene, f"seed{seed:02d}", seed), mask)
        medians.append(s["median"])
        darkest.append(s["p5"])
        clipped.append(s["clipped"])
        print(f"seed {seed:2d}: median {s['median']:5.1f} p5 {s['p5']:5.1f} p95 {s['p95']:5.1f} "
              f"clipped {s['clipped']:.3f} | {describe(scene.appearance.lights)}")
    lo, hi = min(medians), max(medians)
    print(f"{args.count} drawn light sets: median luma {lo:.1f} to {hi:.1f} "
          f"({lo / default['median']:.2f} to {hi / default['median']:.2f} of the default's {default['median']:.1f}); "
          f"the darkest 5th percentile {min(darkest):.1f}; clipped pixels at most {max(clipped):.3f}")


if __name__ == "__main__":
    main()

"""What the right eye sees of one table under each family of randomised appearance (and all together).

    .venv/bin/python docs/figures/make_appearance_figure.py [--seed 0] [--out docs/figures/appearance_families.png]

Renders the right eye's image (`EyeView`) of a wipe and a sweep table (dirt drawn from `seed`), plain and
with each family of `icub_drake.appearance.randomize` drawn from seeds `seed` … (texture, light,
distractors, the head's pose, all of them), and tiles them with their labels.
"""

from __future__ import annotations

import argparse

import numpy as np


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0, help="seed of the dirt and of the first draw (default: 0)")
    parser.add_argument("--out", default="docs/figures/appearance_families.png",
                        help="the picture (default: docs/figures/appearance_families.png)")
    args = parser.parse_args(argv)
    import cv2

    from icub_drake.appearance import FAMILIES, randomize
    from icub_drake.config import load_scenario
    from icub_drake.dirt.sampling import episode_dirt
    from icub_drake.eye_view import EyeView
    from icub_drake.io import write_png

    base = load_scenario("default")
    rows = []
    for task in ("wipe", "sweep"):
        spec = episode_dirt(task, seed=args.seed + 3)
        tiles = []
        for k, families in enumerate([(), *[(f,) for f in FAMILIES], FAMILIES]):
            scene = randomize(base, np.random.default_rng(args.seed + k), families) if families else base
            image = EyeView(scene, lentil_pool=0 if spec.lentils is None else len(spec.lentils)).render(spec)
            label = "plain" if not families else ("all" if len(families) > 1 else families[0])
            cv2.rectangle(image, (0, 0), (8 + 8 * len(label), 18), (255, 255, 255), -1)
            cv2.putText(image, label, (4, 13), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
            tiles.append(image)
        rows.append(np.hstack(tiles))
    write_png(args.out, np.vstack(rows))
    print(f"wrote {args.out}: the right eye's view of a wipe and a sweep table (seed {args.seed + 3}), plain and "
          f"with each family drawn (`.venv/bin/python docs/figures/make_appearance_figure.py --seed {args.seed}`)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

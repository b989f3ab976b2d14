"""The paper's Figs. 5, 6 and 7, remade with this project's data and shipped network, into docs/figures/.

    .venv/bin/python docs/figures/make_paper_figures.py [--count 100] [--seed 7] [--out docs/figures]

- ``fig5_wipe.png``, ``fig5_sweep.png`` (Fig. 5): a demonstration of each task, its image with the three
  frames and the demonstrated trajectory drawn (`icub-drake overlay`);
- ``fig6.png`` (Fig. 6): the PCA of the shipped network's features on the data set's test split, coloured
  by task (`icub-drake evaluate-estimator`);
- ``fig7_wipe.png`` (Fig. 7): what the eye saw before each pass of a wipe (seed 5601) with the network's
  frames and path; the sweep's is the README's ``readme_sweep.png`` (`make_readme_figure.py`).

The demonstrations are a fresh data set of `count` (seed `seed`, not the training set's 0), generated into
a temporary folder with the same command as the training set (`icub-drake demos`). Prints each command.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _run(argv: list[str]) -> None:
    from icub_drake.cli import main

    print("icub-drake " + " ".join(argv), flush=True)
    status = main(argv)
    if status:
        raise SystemExit(f"icub-drake {argv[0]} exited with status {status}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=100, help="demonstrations to generate (default: 100)")
    parser.add_argument("--seed", type=int, default=7, help="their data-set seed (default: 7)")
    parser.add_argument("--out", type=Path, default=HERE, help="folder of the figures (default: docs/figures)")
    args = parser.parse_args(argv)
    from icub_drake.config import DEFAULT_CHECKPOINT
    from icub_drake.demonstrations.dataset import load_dataset

    sys.path.insert(0, str(HERE))
    import make_readme_figure

    args.out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        data = Path(tmp) / "demos"
        _run(["demos", "--count", str(args.count), "--seed", str(args.seed), "--out", str(data), "--no-progress"])
        records = load_dataset(data)
        for task in ("wipe", "sweep"):
            index = next(r["index"] for r in records if r["task"] == task and r["split"] == "test")
            _run(["overlay", "--dataset", str(data), "--index", str(index), "--out", str(args.out / f"fig5_{task}.png")])
        _run(["evaluate-estimator", "--dataset", str(data), "--split", "test", "--ckpt", str(DEFAULT_CHECKPOINT),
              "--out", str(Path(tmp) / "eval")])
        shutil.copyfile(Path(tmp) / "eval" / "fig6.png", args.out / "fig6.png")
    print(f"wrote {args.out / 'fig6.png'}")
    make_readme_figure.main(["--task", "wipe", "--seed", "5601", "--out", str(args.out / "fig7_wipe.png")])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

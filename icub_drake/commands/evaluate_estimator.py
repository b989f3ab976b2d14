"""`icub-drake evaluate-estimator`: the paper's Table I, task accuracy, trajectory AME and Fig. 6 of a checkpoint.

Writes into --out (default: ``<ckpt stem>.eval-<split>/`` beside the checkpoint): ``results.json``,
``table.md`` (Table I's shape, with the paper's figures), ``fig6.png`` (PCA of the fc2 features of every
image, coloured by task) and ``tpgmm.npz`` (the per-task TP-GMMs the trajectory AME used).

The network reads each image as an episode's estimator does: carried to the default scenario's view from
the head pose and table height its demonstration recorded (``--view canonical``), or as the camera gave it
(``--view camera``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from icub_drake.campaign.seeds import seed_arg


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--dataset", type=Path, required=True, metavar="DIR", help="folder written by `icub-drake demos`")
    parser.add_argument("--split", default="test", help="split to evaluate (default test)")
    parser.add_argument("--ckpt", type=Path, required=True, help="checkpoint written by `icub-drake train`")
    parser.add_argument("--out", type=Path, default=None, metavar="DIR", help="output folder")
    parser.add_argument("--tpgmm-seed", type=seed_arg, default=0, help="seed of the 70 demos per task the TP-GMM is fitted on (default 0)")
    parser.add_argument("--view", choices=("canonical", "camera"), default="canonical",
                        help="canonical (default): each image carried to the default head pose and table height, as "
                             "in an episode; camera: the image as the camera gave it")
    parser.add_argument("--threads", type=int, default=None, help="torch CPU threads")


def run(args: argparse.Namespace) -> int:
    import torch

    from icub_drake.io import write_atomic
    from icub_drake.perception.data import load_any
    from icub_drake.perception.estimator import load_estimator
    from icub_drake.perception.evaluation import evaluate, fig6_png, markdown_table, save_tpgmms

    if args.threads is not None:
        torch.set_num_threads(args.threads)
    estimator = load_estimator(args.ckpt)
    data = load_any(args.dataset)
    if args.view == "canonical" and args.dataset.is_dir():
        from icub_drake.perception.canonical_view import canonical_images

        data.images = canonical_images(args.dataset, data.images)
    out = args.out or args.ckpt.with_name(args.ckpt.name.removesuffix(".safetensors") + f".eval-{args.split}")
    results, extras = evaluate(estimator, data, args.split, tpgmm_seed=args.tpgmm_seed)
    results |= {"checkpoint": str(args.ckpt), "dataset": str(args.dataset), "view": args.view, "arch": estimator.arch.name,
                "training": estimator.metadata["training"]}
    write_atomic(out / "results.json", json.dumps(results, indent=1) + "\n")
    write_atomic(out / "table.md", markdown_table(results, f"{estimator.arch.name} ({args.ckpt.name})"))
    everything = estimator.predict(data.images)  # the paper's Fig. 6 uses all 1000 images
    feats = {"positions network" if estimator.arch.name == "paper" else "shared trunk": everything["fc2"]}
    if "fc2_angles" in everything:
        feats["angles network"] = everything["fc2_angles"]
    write_atomic(out / "fig6.png", fig6_png(feats, data.tasks))
    if "models" in extras:
        save_tpgmms(out / "tpgmm.npz", extras["models"], extras["frame_z"], extras["used"])
    print(markdown_table(results, estimator.arch.name))
    print(f"wrote {out}/results.json, table.md, fig6.png" + (", tpgmm.npz" if "models" in extras else ""))
    return 0

"""`icub-drake train`: fit the frame estimator (paper or default architecture) on a demonstration dataset.

Writes CKPT (safetensors with its metadata) and beside it ``<stem>.curve.csv`` / ``.curve.png`` (the
validation curve), ``<stem>.resume.pt`` (rerun the same command to resume) and ``<stem>.config.json``
(the resolved run). Seeded: on CPU the same command gives the same weights. ``--init CKPT`` fine-tunes CKPT
(`perception.training.train`'s `init`).
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
from pathlib import Path

from icub_drake.campaign.seeds import seed_arg


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--dataset", type=Path, required=True, action="append", metavar="DIR",
                        help="folder written by `icub-drake demos`; repeatable: the sets' splits are joined "
                             "(fit with fit, val with val)")
    parser.add_argument("--arch", choices=("paper", "default"), default="default", help="architecture (default: default)")
    parser.add_argument("--out", type=Path, required=True, metavar="CKPT", help="checkpoint path (.safetensors)")
    parser.add_argument("--epochs", type=int, default=None, help="epochs (default: the architecture's recipe)")
    parser.add_argument("--seed", type=seed_arg, default=0, help="seed of initialisation, shuffling, dropout, augmentation (default 0)")
    parser.add_argument("--device", default="auto", help="auto (the default: CUDA when available), cpu, cuda, cuda:1, ...")
    parser.add_argument("--threads", type=int, default=None, help="torch CPU threads (default: torch's choice)")
    parser.add_argument("--train-split", default="fit", help="split to fit on (default fit: the paper's 500)")
    parser.add_argument("--val-split", default="val", help="split for the validation curve (default val: 200)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bars")
    parser.add_argument("--init", type=Path, default=None, metavar="CKPT",
                        help="start from this checkpoint's weights, crop and normaliser (same --arch): fine-tune it "
                             "on --dataset (give the old sets too, as a replay); its sha256 is in the metadata")
    parser.add_argument("--overwrite", action="store_true",
                        help="replace an existing checkpoint at --out that is not this run's (no resume file beside it)")


DEVICE_PATTERN = r"auto|cpu|mps|cuda(:\d+)?"


def resolve_device(name: str) -> str:
    import re

    import torch

    if not re.fullmatch(DEVICE_PATTERN, name):
        raise ValueError(f"--device {name}: expected auto, cpu, mps, cuda or cuda:N")
    if name == "auto":
        return "cuda" if torch.cuda.is_available() else "cpu"
    if name.startswith("cuda") and not torch.cuda.is_available():
        raise ValueError(f"--device {name}: CUDA is not available on this machine; use --device cpu or auto")
    if name.startswith("cuda:") and int(name[5:]) >= torch.cuda.device_count():
        raise ValueError(f"--device {name}: this machine has {torch.cuda.device_count()} CUDA devices")
    if name == "mps" and not torch.backends.mps.is_available():
        raise ValueError("--device mps: MPS is not available on this machine; use --device cpu or auto")
    return name


def run(args: argparse.Namespace) -> int:
    import torch

    from icub_drake.io import write_atomic
    from icub_drake.perception.data import joined, load_any
    from icub_drake.perception.training import RECIPES, check_init, sidecar, train

    if not str(args.out).endswith(".safetensors"):
        raise ValueError(f"--out {args.out}: expected a path ending in .safetensors")
    if args.epochs is not None and args.epochs < 1:
        raise ValueError(f"--epochs {args.epochs}: expected at least 1")
    if args.threads is not None and args.threads < 1:
        raise ValueError(f"--threads {args.threads}: expected at least 1")
    if args.out.is_dir():
        raise ValueError(f"--out {args.out} is a directory; expected a checkpoint path ending in .safetensors")
    resume = sidecar(args.out, ".resume.pt")
    if args.out.exists() and not resume.exists() and not args.overwrite:
        # With its resume file beside it the checkpoint is this command's (a rerun resumes or rewrites it).
        raise ValueError(f"--out {args.out} exists and no {resume.name} is beside it (it is not this run's); "
                         f"give --overwrite to replace it, or another --out")
    if args.init is not None:
        check_init(args.init, args.arch)  # before the data sets are read, which takes minutes
    if args.threads is not None:
        torch.set_num_threads(args.threads)
    device = resolve_device(args.device)
    if device == "cpu":
        torch.use_deterministic_algorithms(True)
    datasets = [str(d) for d in args.dataset]
    data = joined([load_any(d) for d in args.dataset], datasets)
    command = "icub-drake " + " ".join(shlex.quote(a) for a in sys.argv[1:]) if sys.argv[0].endswith("icub-drake") else \
        "icub-drake train " + " ".join(f"--dataset {d}" for d in datasets) + \
        f" --arch {args.arch} --out {args.out} --seed {args.seed}" + (f" --epochs {args.epochs}" if args.epochs else "") + \
        (f" --init {args.init}" if args.init else "")
    config = {"dataset": datasets[0] if len(datasets) == 1 else datasets, "arch": args.arch, "out": str(args.out),
              "seed": args.seed, "device": device,
              "epochs": args.epochs or RECIPES[args.arch].epochs, "threads": torch.get_num_threads(),
              "train_split": args.train_split, "val_split": args.val_split, "command": command,
              **({"init": str(args.init)} if args.init else {})}
    write_atomic(sidecar(args.out, ".config.json"), json.dumps(config, indent=1) + "\n")
    result = train(data, args.arch, args.out, epochs=args.epochs, seed=args.seed, device=device,
                   train_split=args.train_split, val_split=args.val_split, progress=not args.no_progress, command=command,
                   init=args.init)
    v = result["final_val"]
    print(f"{args.out}: val position AME {v['position_ame_m']:.4f} m, angle AME {v['angle_ame_rad']:.3f} rad, "
          f"task accuracy {100 * v['task_accuracy']:.1f} %, {result['mean_epoch_seconds']:.1f} s/epoch")
    return 0

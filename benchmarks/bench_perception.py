"""Frame estimator costs: CPU latency per image at batch 1, training time per epoch, weights size.

Latency is the whole callable `FrameEstimator` uses (input checks, crop/resize, network, decoding) on a
real-looking image, median of `--repeats` calls after warm-up, at 1 and 2 torch threads. Training time
per epoch is measured on `--train-steps` optimiser steps of the architecture's recipe (batch size,
augmentation) scaled to the 500-image fit split, and, when `--curve` files are given, also read from the
training runs' curves (those runs shared the CPU with other work). Weights size: float32 parameters,
and the checkpoint file when given. Writes benchmarks/perception_results.md.

    .venv/bin/python benchmarks/bench_perception.py [--ckpt default=PATH --ckpt paper=PATH] [--curve arch=CSV]
"""

from __future__ import annotations

import argparse
import csv
import datetime
import os
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from icub_drake.io import write_atomic
from icub_drake.perception.data import FrameData, Normaliser, prepare_images
from icub_drake.perception.estimator import CnnEstimator, load_estimator
from icub_drake.perception.networks import ARCHS
from icub_drake.perception.training import RECIPES, augment, losses

RESULTS = Path(__file__).with_name("perception_results.md")


def test_image(seed: int = 0) -> np.ndarray:
    """A table-like image: grey table, dark bin, a red stroke, so no check refuses it."""
    img = np.full((240, 320, 3), 205, np.uint8)
    img[200:] = (60, 60, 70)
    img[140:144, 150:200] = (190, 25, 25)
    return img


def estimator_for(arch_name: str, ckpt: str | None) -> CnnEstimator:
    if ckpt:
        return load_estimator(ckpt)
    arch = ARCHS[arch_name]
    norm = Normaliser(np.full(3, 128.0), np.zeros(6), np.ones(6), np.zeros(6), np.ones(6))
    return CnnEstimator(arch.build().eval(), arch, norm, {})


def latency_ms(est: CnnEstimator, threads: int, repeats: int) -> float:
    torch.set_num_threads(threads)
    img = test_image()
    for _ in range(3):
        est(img)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        est(img)
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times)


def epoch_seconds(arch_name: str, steps: int, threads: int) -> float:
    torch.set_num_threads(threads)
    arch, recipe = ARCHS[arch_name], RECIPES[arch_name]
    torch.manual_seed(0)
    model = arch.build().train()
    opt = torch.optim.SGD(model.parameters(), lr=1e-4) if recipe.optimizer == "sgd" else torch.optim.AdamW(model.parameters())
    x_u8 = prepare_images(np.repeat(test_image()[None], recipe.batch_size, 0), arch.size, arch.crop)
    pos, ang, task = torch.zeros(recipe.batch_size, 6), torch.zeros(recipe.batch_size, 6), torch.zeros(recipe.batch_size, dtype=torch.long)
    gen = torch.Generator().manual_seed(0)
    times = []
    for i in range(steps + 1):
        t0 = time.perf_counter()
        x = x_u8.float()
        if recipe.augment:
            x = augment(x, gen)
        loss = losses(arch_name, model((x - 128.0) / 64.0), pos, ang, task)
        opt.zero_grad()
        loss.backward()
        opt.step()
        if i:  # the first step allocates
            times.append(time.perf_counter() - t0)
    return statistics.median(times) * (500 / recipe.batch_size)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ckpt", action="append", default=[], metavar="ARCH=PATH")
    parser.add_argument("--curve", action="append", default=[], metavar="ARCH=CSV")
    parser.add_argument("--repeats", type=int, default=50)
    parser.add_argument("--train-steps", type=int, default=3)
    args = parser.parse_args()
    ckpts = dict(a.split("=", 1) for a in args.ckpt)
    curves = dict(a.split("=", 1) for a in args.curve)
    rows = []
    for name in ("default", "paper"):
        est = estimator_for(name, ckpts.get(name))
        n_params = sum(p.numel() for p in est.model.parameters())
        lat = {t: latency_ms(est, t, args.repeats if name == "default" else max(5, args.repeats // 10)) for t in (1, 2)}
        epoch = epoch_seconds(name, args.train_steps, 2)
        run_epoch = ""
        if name in curves:
            secs = [float(r["epoch_seconds"]) for r in csv.DictReader(open(curves[name]))]
            run_epoch = f"{statistics.median(secs):.0f} (median of {len(secs)})"
        size = f"{Path(ckpts[name]).stat().st_size / 1e6:.1f}" if name in ckpts else "—"
        rows.append(f"| {name} | {ARCHS[name].size[0]}×{ARCHS[name].size[1]} | {lat[1]:.1f} | {lat[2]:.1f} | {epoch:.0f} | "
                    f"{run_epoch or '—'} | {n_params / 1e6:.2f} M, {4 * n_params / 1e6:.1f} MB | {size} |")
        print(rows[-1], flush=True)
    command = "python benchmarks/bench_perception.py " + " ".join(sys.argv[1:])
    lines = [
        "# Frame estimator: cost", "",
        f"Measured {datetime.date.today().isoformat()} on {platform.machine()} with {os.cpu_count()} cores "
        f"({platform.processor() or platform.platform()}), torch {torch.__version__}, no GPU; command `{command}`.",
        "The machine was shared with other jobs: figures are upper bounds.", "",
        "| arch | input | latency batch 1, 1 thread (ms) | 2 threads (ms) | train s/epoch (500 images, measured steps) | "
        "train s/epoch in the training run | parameters, float32 | checkpoint (MB) |",
        "|---|---|---|---|---|---|---|---|", *rows, "",
        "Latency: the whole estimator callable (checks, crop/resize, network, decoding), median. "
        "Targets: default ≤ 15 ms per image; default training ≤ 30 min; shipped weights ≤ 20 MB.",
    ]
    write_atomic(RESULTS, "\n".join(lines) + "\n")
    print(f"wrote {RESULTS}")


if __name__ == "__main__":
    main()

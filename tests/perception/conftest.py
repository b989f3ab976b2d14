"""Fixtures: a tiny synthetic dataset (no rendering) and a checkpoint trained on it for one epoch."""

from __future__ import annotations

import numpy as np
import pytest
import torch

torch.set_num_threads(1)  # the machine is shared; these networks are small


def synthetic_data(n: int = 24, seed: int = 0):
    """FrameData of grey images with a red bar (wipe) or brown dots (sweep) inside the default crop, the
    frames a linear function of where the mark is — enough to test plumbing, not accuracy."""
    from icub_drake.perception.data import FrameData, paper_splits

    rng = np.random.default_rng(seed)
    images = np.full((n, 240, 320, 3), 200, np.uint8)
    images[:, 200:, :] = (60, 60, 70)
    tasks = np.arange(n) % 2
    frames = np.zeros((n, 3, 3))
    for i in range(n):
        r, c = int(rng.integers(115, 175)), int(rng.integers(125, 250))
        if tasks[i] == 0:
            images[i, r:r + 4, c - 10:c + 10] = (200, 20, 20)
        else:
            for dr, dc in rng.integers(-8, 8, (12, 2)):
                images[i, r + dr:r + dr + 2, c + dc:c + dc + 2] = (120, 80, 40)
        x, y = -0.19 - (r - 115) / 60 * 0.08, 0.03 + (c - 125) / 125 * 0.22
        frames[i] = [[x, y - 0.03, 0.3], [x, y, 1.0], [x, y + 0.03, -2.0]]
    traj = np.linspace(frames[:, 0, :2], frames[:, 2, :2], 200, axis=1)
    traj = np.concatenate([traj, np.full((n, 200, 1), -0.03)], -1)
    return FrameData(images, tasks, frames, traj, paper_splits(tasks))


@pytest.fixture(scope="session")
def tiny_data():
    return synthetic_data()


@pytest.fixture(scope="session")
def tiny_ckpt(tiny_data, tmp_path_factory):
    from icub_drake.perception.training import train

    out = tmp_path_factory.mktemp("ckpt") / "tiny.safetensors"
    train(tiny_data, "default", out, epochs=1, seed=0, progress=False)
    return out

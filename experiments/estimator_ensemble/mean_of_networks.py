"""`MeanOfNetworks`: several networks read as one, by averaging their readings."""

from __future__ import annotations

import numpy as np


class MeanOfNetworks:
    """The mean of several `CnnEstimator`s: mean task probabilities, and per frame the mean position and
    the circular mean heading (a sweep's final heading is near ±π, where an arithmetic mean points the
    wrong way). ``read(image)`` → (probabilities (2,), frames (3, 3)) for `estimators.EpisodeTask`;
    ``predict(images (N, 240, 320, 3))`` → tasks, task_prob, frames as `CnnEstimator.predict`."""

    def __init__(self, networks):
        self.networks = list(networks)

    def read(self, image: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        reads = [network.read(image) for network in self.networks]
        return np.mean([p for p, _ in reads], axis=0), _mean_frames(np.stack([f for _, f in reads]))

    def predict(self, images: np.ndarray, batch_size: int = 64) -> dict[str, np.ndarray]:
        ys = [network.predict(images, batch_size) for network in self.networks]
        prob = np.mean([y["task_prob"] for y in ys], axis=0)
        frames = _mean_frames(np.stack([y["frames"] for y in ys]))
        return {"frames": frames, "task_prob": prob, "tasks": prob.argmax(-1)}


def _mean_frames(frames: np.ndarray) -> np.ndarray:
    """frames (M networks, ..., 3) rows (x, y, θ) -> (..., 3): mean x, y; circular mean θ."""
    out = frames.mean(axis=0)
    out[..., 2] = np.arctan2(np.sin(frames[..., 2]).mean(axis=0), np.cos(frames[..., 2]).mean(axis=0))
    return out

"""`MeanOfNetworks`: several networks read as one, by averaging their readings.

Run as a script, it prints each network's reading of one eye image (a 320×240 RGB PNG, as the look
images of a run folder) and their mean:

    .venv/bin/python experiments/estimator_ensemble/mean_of_networks.py --ckpt A.safetensors --ckpt B.safetensors IMAGE.png
"""

from __future__ import annotations

import argparse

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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ckpt", action="append", required=True, help="a network (repeatable)")
    ap.add_argument("image", help="a 320×240 RGB image of the right eye (PNG)")
    args = ap.parse_args()
    import cv2

    from icub_drake.perception.estimator import load_estimator
    from icub_drake.tasks import TASKS

    bgr = cv2.imread(args.image, cv2.IMREAD_COLOR)
    if bgr is None or bgr.shape[:2] != (240, 320):
        ap.error(f"{args.image}: expected a 320×240 RGB image, got "
                 f"{'no readable image' if bgr is None else f'{bgr.shape[1]}×{bgr.shape[0]}'}")
    image = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
    networks = {c: load_estimator(c, num_threads=1) for c in args.ckpt}
    for name, reader in {**networks, "mean": MeanOfNetworks(networks.values())}.items():
        prob, frames = reader.read(image)
        print(f"{name}: p({', '.join(TASKS)}) = {np.round(prob.astype(float), 3).tolist()}; frames (x, y, θ) = {np.round(frames.astype(float), 3).tolist()}")


if __name__ == "__main__":
    main()

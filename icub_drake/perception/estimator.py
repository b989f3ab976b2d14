"""The trained network as the callable `icub_drake.systems.frame_estimator.FrameEstimator` takes.

``load_estimator(path)`` -> `CnnEstimator`; ``estimator(image)`` with image (240, 320, 3) uint8 RGB returns
(task, frames (3, 3)) rows (x, y, θ) of the initial, intermediate and final frames, root frame, metres
and radians (θ in (−π, π]).

Bad input is an error, never a guess (a wrong frame drives the arm somewhere): an image of the wrong
shape or dtype raises ValueError naming it; a blank image (all pixels within `BLANK_RANGE` grey levels of
each other, e.g. the all-black frame of a camera that rendered nothing) raises `BlankImageError`; a
non-finite network output raises `EstimatorOutputError`.
"""

from __future__ import annotations

import numpy as np
import torch

from .checkpoint import load_checkpoint
from .data import IMAGE_SHAPE, TASKS, prepare_images

# A real view of the table spans > 100 grey levels (white table, dark bin, blue background).
BLANK_RANGE = 8


class BlankImageError(ValueError):
    """The image shows nothing (constant colour): the camera gave no view of the table."""


class EstimatorOutputError(RuntimeError):
    """The network produced non-finite numbers."""


def check_image(image) -> np.ndarray:
    """The image as (240, 320, 3) uint8, or ValueError / BlankImageError saying what is wrong with it."""
    if not isinstance(image, np.ndarray):
        raise ValueError(f"image is a {type(image).__name__}; expected a numpy array (240, 320, 3) uint8 RGB")
    if image.shape != IMAGE_SHAPE:
        raise ValueError(f"image has shape {image.shape}; expected (240, 320, 3) RGB (height, width, channel)")
    if image.dtype != np.uint8:
        raise ValueError(f"image has dtype {image.dtype}; expected uint8 (0–255)")
    if int(image.max()) - int(image.min()) < BLANK_RANGE:
        raise BlankImageError(f"image is blank (all pixels within {BLANK_RANGE} levels of {int(image.min())}); "
                              f"expected the right-eye view of the table")
    return image


class CnnEstimator:
    """image (240, 320, 3) uint8 -> (task, frames (3, 3)); batched use via `predict`."""

    def __init__(self, model: torch.nn.Module, arch, normaliser, metadata: dict, device: str = "cpu"):
        self.model, self.arch, self.normaliser, self.metadata = model, arch, normaliser, metadata
        self.device = torch.device(device)

    @torch.no_grad()
    def predict(self, images: np.ndarray, batch_size: int = 64) -> dict[str, np.ndarray]:
        """images (N, 240, 320, 3) uint8 -> tasks (N,) int, task_prob (N, 2), frames (N, 3, 3), fc2 (N, F)
        [, fc2_angles (N, 4096) for the paper arch]. No checks beyond shape: for evaluation of datasets."""
        out: dict[str, list] = {}
        for s in range(0, len(images), batch_size):
            x = prepare_images(images[s:s + batch_size], self.arch.size, self.arch.crop).to(self.device)
            y = self.model(self.normaliser.input(x))
            frames = self.normaliser.frames(y["pos"].double().cpu().numpy(), y["ang"].double().cpu().numpy())
            prob = torch.softmax(y["task"].float(), -1).cpu().numpy()
            batch = {"frames": frames, "task_prob": prob, "tasks": prob.argmax(-1), "fc2": y["fc2"].cpu().numpy()}
            if "fc2_angles" in y:
                batch["fc2_angles"] = y["fc2_angles"].cpu().numpy()
            for k, v in batch.items():
                out.setdefault(k, []).append(v)
        return {k: np.concatenate(v) for k, v in out.items()}

    def read(self, image: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """image (240, 320, 3) uint8 -> (task probabilities (2,) in `TASKS` order, frames (3, 3))."""
        image = check_image(image)
        y = self.predict(image[None])
        frames, prob = y["frames"][0], y["task_prob"][0]
        if not (np.isfinite(frames).all() and np.isfinite(prob).all()):
            raise EstimatorOutputError(f"the network's output is not finite (frames {frames.tolist()}, task "
                                       f"probabilities {prob.tolist()}); the checkpoint's weights may be corrupt")
        return prob, frames

    def __call__(self, image: np.ndarray) -> tuple[str, np.ndarray]:
        prob, frames = self.read(image)
        return TASKS[int(prob.argmax())], frames


def load_estimator(path, device: str = "cpu", num_threads: int | None = None) -> CnnEstimator:
    """The estimator of a checkpoint written by `icub-drake train` (see `checkpoint.load_checkpoint`).

    num_threads: torch intra-op threads for inference (None: leave torch's setting); batch-1 inference of
    the default network is fastest on 1–2 threads.
    """
    if num_threads is not None:
        torch.set_num_threads(num_threads)
    model, arch, normaliser, meta = load_checkpoint(path, device)
    return CnnEstimator(model, arch, normaliser, meta, device)

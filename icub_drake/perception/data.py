"""Arrays in, network tensors out: the estimator's view of a demonstration dataset (torch, no pydrake).

A dataset here is five arrays — images (N, 240, 320, 3) uint8 RGB, tasks (N,) in {0: wipe, 1: sweep},
frames (N, 3, 3) rows (x, y, θ) of the initial, intermediate and final frames in the robot root frame
(metres, radians), trajectories (N, 200, 3) and named splits (index arrays) — whatever wrote them
(`icub_drake.demonstrations`, or the dev sets of the tests). Targets follow the paper: positions
(x1, y1, x2, y2, x3, y3) and orientations as (sin θ1, cos θ1, sin θ2, cos θ2, sin θ3, cos θ3).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch

from icub_drake.tasks import TASKS

IMAGE_SHAPE = (240, 320, 3)


@dataclass
class FrameData:
    """images (N, 240, 320, 3) uint8; tasks (N,) int; frames (N, 3, 3); trajectories (N, 200, 3) or None;
    splits: name -> indices (n,), e.g. "train" (700), "test" (300), "fit" (500), "val" (200)."""

    images: np.ndarray
    tasks: np.ndarray
    frames: np.ndarray
    trajectories: np.ndarray | None = None
    splits: dict[str, np.ndarray] = field(default_factory=dict)

    def __post_init__(self):
        self.images = np.asarray(self.images)
        if self.images.ndim != 4 or self.images.shape[1:] != IMAGE_SHAPE or self.images.dtype != np.uint8:
            raise ValueError(f"images have shape {self.images.shape} and dtype {self.images.dtype}; "
                             f"expected (N, 240, 320, 3) uint8 RGB")
        n = len(self.images)
        self.tasks = np.asarray(self.tasks).astype(np.int64)
        if self.tasks.shape != (n,) or not np.isin(self.tasks, (0, 1)).all():
            raise ValueError(f"tasks must have shape ({n},) with values 0 (wipe) or 1 (sweep); got shape "
                             f"{self.tasks.shape}, values {np.unique(self.tasks)[:5].tolist()}")
        self.frames = np.asarray(self.frames, dtype=np.float64)
        if self.frames.shape != (n, 3, 3) or not np.isfinite(self.frames).all():
            raise ValueError(f"frames must be finite with shape ({n}, 3, 3); got shape {self.frames.shape}")
        if self.trajectories is not None:
            self.trajectories = np.asarray(self.trajectories, dtype=np.float64)
            if self.trajectories.ndim != 3 or self.trajectories.shape[0] != n or self.trajectories.shape[2] != 3:
                raise ValueError(f"trajectories must have shape ({n}, n_steps, 3); got {self.trajectories.shape}")
        for name, idx in self.splits.items():
            idx = np.asarray(idx, dtype=np.int64)
            if idx.ndim != 1 or (idx.size and (idx.min() < 0 or idx.max() >= n)):
                raise ValueError(f"split {name!r} must hold indices in [0, {n}); got shape {idx.shape}")
            self.splits[name] = idx

    def __len__(self) -> int:
        return len(self.images)

    def split(self, name: str) -> np.ndarray:
        if name not in self.splits:
            raise ValueError(f"split {name!r} not in the dataset; it has {sorted(self.splits)}")
        return self.splits[name]


def paper_splits(tasks: np.ndarray, seed: int = 0) -> dict[str, np.ndarray]:
    """The paper's splits, stratified by task: train 70 % / test 30 %, and train into fit 5/7 / val 2/7.

    For 1000 demos that is 700 / 300 and 500 / 200, as in Section III. Used only when a dataset brings
    no splits of its own (the dev sets).
    """
    rng = np.random.default_rng(seed)
    parts = {"train": [], "test": [], "fit": [], "val": []}
    for task in (0, 1):
        idx = rng.permutation(np.flatnonzero(np.asarray(tasks) == task))
        n_train = int(round(0.7 * len(idx)))
        n_fit = int(round(len(idx) * 0.5))
        parts["train"].append(idx[:n_train])
        parts["test"].append(idx[n_train:])
        parts["fit"].append(idx[:n_fit])
        parts["val"].append(idx[n_fit:n_train])
    return {k: np.sort(np.concatenate(v)) for k, v in parts.items()}


def load_npz(path) -> FrameData:
    """A dev set written by ``tests/perception/devdata.py`` (arrays images, tasks, frames[, trajectories])."""
    with np.load(path) as d:
        missing = [k for k in ("images", "tasks", "frames") if k not in d]
        if missing:
            raise ValueError(f"{path} lacks arrays {missing}; expected images, tasks, frames[, trajectories]")
        splits = {k[6:]: d[k] for k in d.files if k.startswith("split_")}
        data = FrameData(d["images"], d["tasks"], d["frames"], d["trajectories"] if "trajectories" in d else None)
    data.splits = splits or paper_splits(data.tasks)
    data.__post_init__()
    return data


def encode_targets(frames: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """frames (N, 3, 3) -> positions (N, 6) as (x1, y1, x2, y2, x3, y3), angles (N, 6) as (sin θ1, cos θ1, ...)."""
    frames = np.asarray(frames, dtype=np.float64)
    pos = frames[:, :, :2].reshape(len(frames), 6)
    ang = np.stack([np.sin(frames[:, :, 2]), np.cos(frames[:, :, 2])], -1).reshape(len(frames), 6)
    return pos, ang


def decode_targets(pos: np.ndarray, ang: np.ndarray) -> np.ndarray:
    """Inverse of `encode_targets`: positions (N, 6), angles (N, 6) (any scale) -> frames (N, 3, 3)."""
    pos = np.asarray(pos, dtype=np.float64).reshape(-1, 3, 2)
    ang = np.asarray(ang, dtype=np.float64).reshape(-1, 3, 2)
    return np.concatenate([pos, np.arctan2(ang[..., 0], ang[..., 1])[..., None]], -1)


def prepare_images(images: np.ndarray, size: tuple[int, int], crop: tuple[int, int, int, int] | None = None) -> torch.Tensor:
    """images (N, 240, 320, 3) uint8 -> (N, 3, H, W) uint8 for size = (W, H).

    crop = (top, left, height, width) in the 320×240 image, cut before resizing. The camera is fixed, so a
    fixed crop keeps every table point at the same pixel: the labels stay right (unlike random crops).
    Area interpolation so that 5 mm lentils (2–3 px) fade rather than vanish when shrunk.
    """
    import cv2

    images = np.asarray(images)
    if images.ndim == 3:
        images = images[None]
    if crop is not None:
        top, left, h, w = crop
        images = images[:, top:top + h, left:left + w]
    out = np.empty((len(images), size[1], size[0], 3), np.uint8)
    for i, im in enumerate(images):
        out[i] = im if im.shape[1::-1] == tuple(size) else cv2.resize(im, size, interpolation=cv2.INTER_AREA)
    return torch.from_numpy(out).permute(0, 3, 1, 2).contiguous()


@dataclass
class Normaliser:
    """What the network subtracts and divides: rgb_mean (3,) of the training images (0–255), and the
    labels' mean and std: pos_mean (6,), pos_std (6,), ang_mean (6,), ang_std (6,)."""

    rgb_mean: np.ndarray
    pos_mean: np.ndarray
    pos_std: np.ndarray
    ang_mean: np.ndarray
    ang_std: np.ndarray

    @classmethod
    def fit(cls, images: torch.Tensor, frames: np.ndarray, isotropic: bool, normalise_angles: bool) -> "Normaliser":
        """images (N, 3, H, W) uint8; frames (N, 3, 3). isotropic: one std for all six coordinates, so a
        distance in normalised units is a distance in metres (the default's loss is a distance)."""
        pos, ang = encode_targets(frames)
        rgb = images.double().mean(dim=(0, 2, 3)).numpy()
        pos_std = np.full(6, pos.std(0).mean()) if isotropic else pos.std(0)
        if normalise_angles:
            ang_mean, ang_std = ang.mean(0), ang.std(0)
        else:
            ang_mean, ang_std = np.zeros(6), np.ones(6)
        return cls(rgb, pos.mean(0), np.maximum(pos_std, 1e-6), ang_mean, np.maximum(ang_std, 1e-6))

    def to_dict(self) -> dict[str, list[float]]:
        return {k: np.asarray(getattr(self, k), float).tolist() for k in self.__dataclass_fields__}

    @classmethod
    def from_dict(cls, d: dict) -> "Normaliser":
        """ValueError naming the field when one is missing, of the wrong length, not finite or a std ≤ 0."""
        out = {}
        for k in cls.__dataclass_fields__:
            if not isinstance(d, dict) or d.get(k) is None:
                raise ValueError(f"normaliser.{k} is missing")
            try:
                v = np.asarray(d[k], dtype=np.float64)
            except (TypeError, ValueError):
                raise ValueError(f"normaliser.{k} is {str(d[k])[:60]}; expected a list of numbers") from None
            n = 3 if k == "rgb_mean" else 6
            if v.shape != (n,) or not np.all(np.isfinite(v)) or (k.endswith("_std") and np.any(v <= 0)):
                raise ValueError(f"normaliser.{k} is {np.ravel(v)[:6].tolist()}; expected {n} finite values"
                                 f"{' > 0' if k.endswith('_std') else ''}")
            out[k] = v
        return cls(**out)

    def targets(self, frames: np.ndarray) -> tuple[torch.Tensor, torch.Tensor]:
        """frames (N, 3, 3) -> normalised positions (N, 6), angles (N, 6), float32."""
        pos, ang = encode_targets(frames)
        return (torch.from_numpy((pos - self.pos_mean) / self.pos_std).float(),
                torch.from_numpy((ang - self.ang_mean) / self.ang_std).float())

    def frames(self, pos: np.ndarray, ang: np.ndarray) -> np.ndarray:
        """Network outputs (N, 6), (N, 6) -> frames (N, 3, 3) in metres and radians."""
        return decode_targets(pos * self.pos_std + self.pos_mean, ang * self.ang_std + self.ang_mean)

    def input(self, images_u8: torch.Tensor) -> torch.Tensor:
        """(B, 3, H, W) uint8 -> float32 minus the training images' mean RGB, scaled to about unit range."""
        mean = torch.as_tensor(self.rgb_mean, dtype=torch.float32, device=images_u8.device).view(1, 3, 1, 1)
        return (images_u8.float() - mean) / 64.0


def load_demonstrations(path, require_complete: bool = True) -> FrameData:
    """The dataset written by `icub-drake demos` (`icub_drake.demonstrations.dataset.load_dataset`).

    Splits: "train" / "test" from each demo's ``split``, "fit" / "val" from its ``fig4`` (the paper's
    500 / 200 of the training set). Trajectories are the 200-point contact segments' [x, y, z].
    """
    import cv2

    from icub_drake.demonstrations.dataset import load_dataset

    records = load_dataset(path, require_complete=require_complete)
    if not records:
        raise ValueError(f"{path}: the dataset holds no finished demonstration")
    images = []
    for r in records:
        bgr = cv2.imread(str(r["folder"] / "image.png"), cv2.IMREAD_COLOR)
        if bgr is None:
            raise ValueError(f"demo {r['id']}: image.png could not be read as an image")
        images.append(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB))
    splits = {name: np.array([i for i, r in enumerate(records) if r[key] == name], np.int64)
              for key, names in (("split", ("train", "test")), ("fig4", ("fit", "val"))) for name in names}
    return FrameData(np.stack(images), np.array([TASKS.index(r["task"]) for r in records]),
                     np.array([r["frames"] for r in records]), np.array([r["trajectory"] for r in records])[:, :, 1:],
                     {k: v for k, v in splits.items() if v.size})


def joined(parts: list[FrameData], names: list[str] | None = None) -> FrameData:
    """The data sets `parts` one after the other, split by split (fit with fit, test with test; each one's
    indices moved by the demonstrations before it). `names` (one per part) label the errors. A single
    part is returned as it is (a data set's images are ~0.7 GB: no copy)."""
    if not parts:
        raise ValueError("no data set given; expected at least one")
    names = names or [f"data set {i + 1}" for i in range(len(parts))]
    shapes = {p.images.shape[1:] for p in parts}
    if len(shapes) > 1:
        raise ValueError(f"data sets {names}: images of shapes {sorted(shapes)}; expected one shape")
    for name, p in zip(names, parts):
        if set(p.splits) != set(parts[0].splits):
            raise ValueError(f"data set {name}: splits {sorted(p.splits)}; expected those of {names[0]}, "
                             f"{sorted(parts[0].splits)}")
    if len(parts) == 1:
        return parts[0]
    lengths = {p.trajectories.shape[1] if p.trajectories is not None else None for p in parts}
    trajectories = np.concatenate([p.trajectories for p in parts]) if None not in lengths and len(lengths) == 1 else None
    offsets = np.cumsum([0] + [len(p) for p in parts[:-1]])
    return FrameData(np.concatenate([p.images for p in parts]), np.concatenate([p.tasks for p in parts]),
                     np.concatenate([p.frames for p in parts]), trajectories,
                     {k: np.concatenate([p.splits[k] + o for p, o in zip(parts, offsets)]) for k in parts[0].splits})


def load_any(path, require_complete: bool = True) -> FrameData:
    """A `icub-drake demos` folder, or a dev-set npz (tests and development only)."""
    from pathlib import Path

    path = Path(path)
    if path.is_dir():
        return load_demonstrations(path, require_complete)
    if path.suffix == ".npz" and path.is_file():
        return load_npz(path)
    raise FileNotFoundError(f"--dataset {path}: expected a folder written by `icub-drake demos` (or a dev .npz)")

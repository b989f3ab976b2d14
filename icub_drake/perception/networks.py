"""The two architectures: the paper's pair of AlexNets and the project's default, one small shared trunk.

Both map a normalised image batch (B, 3, H, W) float32 to a dict of outputs: ``pos`` (B, 6) normalised
positions (x1, y1, x2, y2, x3, y3), ``ang`` (B, 6) normalised (sin θ, cos θ) per frame, ``task`` (B, 2)
logits (wipe, sweep) and ``fc2`` (B, F) the second fully connected layer's activations (the paper's
"FullConn 2", Fig. 6). `ARCHS` holds each architecture's input size, crop and constructor.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import nn


class AlexNet6(nn.Module):
    """AlexNet (Krizhevsky 2012, Caffe's single-tower layout) with a 6-node output layer (paper Fig. 3).

    conv 96@11×11/4, LRN, pool → conv 256@5×5 (2 groups), LRN, pool → conv 384@3×3 → conv 384@3×3 (2 groups)
    → conv 256@3×3 (2 groups), pool → fc 4096, dropout 0.5 → fc 4096, dropout 0.5 → fc 6. Input (B, 3, 227, 227).
    """

    def __init__(self, n_out: int = 6):
        super().__init__()
        self.features = nn.Sequential(
            nn.Conv2d(3, 96, 11, stride=4), nn.ReLU(inplace=True), nn.LocalResponseNorm(5, 1e-4, 0.75, 1.0),
            nn.MaxPool2d(3, 2),
            nn.Conv2d(96, 256, 5, padding=2, groups=2), nn.ReLU(inplace=True), nn.LocalResponseNorm(5, 1e-4, 0.75, 1.0),
            nn.MaxPool2d(3, 2),
            nn.Conv2d(256, 384, 3, padding=1), nn.ReLU(inplace=True),
            nn.Conv2d(384, 384, 3, padding=1, groups=2), nn.ReLU(inplace=True),
            nn.Conv2d(384, 256, 3, padding=1, groups=2), nn.ReLU(inplace=True),
            nn.MaxPool2d(3, 2),
        )
        self.fc1 = nn.Sequential(nn.Flatten(), nn.Linear(256 * 6 * 6, 4096), nn.ReLU(inplace=True), nn.Dropout(0.5))
        self.fc2 = nn.Sequential(nn.Linear(4096, 4096), nn.ReLU(inplace=True), nn.Dropout(0.5))
        self.out = nn.Linear(4096, n_out)

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """x (B, 3, 227, 227) -> output (B, n_out), fc2 features (B, 4096)."""
        f = self.fc2(self.fc1(self.features(x)))
        return self.out(f), f


class PaperEstimator(nn.Module):
    """The paper's two networks side by side: one for positions, one for orientations (sin, cos).

    The paper has no task output; it shows (Fig. 6) that the positions network's fc2 features separate the
    tasks. ``task_head`` makes that explicit: a linear classifier on those features, fitted after training
    with the networks frozen (`icub_drake.perception.training.fit_task_head`).
    """

    def __init__(self):
        super().__init__()
        self.positions = AlexNet6()
        self.angles = AlexNet6()
        self.task_head = nn.Linear(4096, 2)

    def forward(self, x: torch.Tensor) -> dict[str, torch.Tensor]:
        pos, fc2 = self.positions(x)
        ang, fc2_angles = self.angles(x)
        return {"pos": pos, "ang": ang, "task": self.task_head(fc2.detach()), "fc2": fc2, "fc2_angles": fc2_angles}


def _block(c_in: int, c_out: int, stride: int) -> nn.Sequential:
    return nn.Sequential(nn.Conv2d(c_in, c_out, 3, stride=stride, padding=1, bias=False), nn.BatchNorm2d(c_out),
                         nn.ReLU(inplace=True))


class SharedTrunkNet(nn.Module):
    """The default: one small conv trunk, two fully connected layers, three heads (positions, angles, task).

    Input (B, 3, 96, 160), a fixed crop of the table region. Coordinates are regressed from a flattened
    feature map (not a global pool), so the network keeps where on the table it saw the dirt; two
    coordinate channels (CoordConv) make position a feature the first layer can use directly.
    """

    def __init__(self, width: int = 32, height: int = 96, in_width: int = 160, dropout: float = 0.2):
        super().__init__()
        w = width
        self.features = nn.Sequential(
            _block(5, w // 2 + 8, 2),               # 48×80, 24 channels: a 2 px lentil still lands in a 3×3
            _block(w // 2 + 8, w, 2),                # 24×40
            _block(w, w, 1),
            _block(w, 3 * w // 2, 2),               # 12×20
            _block(3 * w // 2, 2 * w, 1),
            _block(2 * w, 3 * w, 2),                # 6×10
            _block(3 * w, 4 * w, 2),                # 3×5
        )
        n_flat = 4 * w * ((height + 31) // 32) * ((in_width + 31) // 32)
        self.fc1 = nn.Sequential(nn.Flatten(), nn.Linear(n_flat, 256), nn.ReLU(inplace=True), nn.Dropout(dropout))
        self.fc2 = nn.Sequential(nn.Linear(256, 128), nn.ReLU(inplace=True))
        self.pos = nn.Linear(128, 6)
        self.ang = nn.Linear(128, 6)
        self.task = nn.Linear(128, 2)
        ys, xs = torch.meshgrid(torch.linspace(-1, 1, height), torch.linspace(-1, 1, in_width), indexing="ij")
        self.register_buffer("coords", torch.stack([xs, ys])[None], persistent=False)

    def forward(self, x: torch.Tensor) -> dict[str, torch.Tensor]:
        x = torch.cat([x, self.coords.expand(len(x), -1, -1, -1)], 1)
        f = self.fc2(self.fc1(self.features(x)))
        return {"pos": self.pos(f), "ang": self.ang(f), "task": self.task(f), "fc2": f}


@dataclass(frozen=True)
class Arch:
    """An architecture: input size (W, H), crop (top, left, height, width) of the 320×240 image or None,
    whether labels are normalised per coordinate (paper) or with one position scale (default)."""

    name: str
    size: tuple[int, int]
    crop: tuple[int, int, int, int] | None
    isotropic: bool
    normalise_angles: bool

    def build(self) -> nn.Module:
        return PaperEstimator() if self.name == "paper" else SharedTrunkNet()


# Crop of the default: the table region where dirt can lie (the samplers' x −0.27…−0.19, y 0.03…0.25 m,
# and what a sweep pushes along the front edge up to y 0.30), with a margin: rows 96–207, columns
# 104–295 (the edge at y 0.30 projects to column 287, the front left corner to row 201), resized to
# 160×96. Checkpoints record the crop they were trained on (`checkpoint`).
DEFAULT_CROP = (96, 104, 112, 192)
ARCHS = {
    "paper": Arch("paper", (227, 227), None, isotropic=False, normalise_angles=True),
    "default": Arch("default", (160, 96), DEFAULT_CROP, isotropic=True, normalise_angles=False),
}

"""The CNN frame estimator (torch, no pydrake): image (240, 320, 3) uint8 -> task and three (x, y, θ) frames.

- `data`: dataset arrays, splits, label encoding and normalisation, image preparation.
- `networks`: the paper's two AlexNets and the default shared-trunk network (`ARCHS`).
- `training`: seeded, resumable training with a validation curve.
- `checkpoint`: safetensors weights with their metadata, checked on load.
- `estimator`: ``load_estimator(path)`` -> the callable `icub_drake.systems.frame_estimator.FrameEstimator` takes.
- `evaluation`: the paper's Table I, task accuracy, trajectory AME through the TP-GMM, Fig. 6.
"""

from .estimator import BlankImageError, EstimatorOutputError, load_estimator

__all__ = ["BlankImageError", "EstimatorOutputError", "load_estimator"]

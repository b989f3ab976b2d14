"""Checkpoints: weights as safetensors, with the metadata needed to use them in the file's own header.

One file holds everything inference needs: the tensors of the model's state dict and, as safetensors
string metadata, ``format`` (`FORMAT`), ``arch`` (a key of `networks.ARCHS`), ``crop`` (JSON: the image crop
it was trained on, `networks.Arch.crop`; a file without it has `UNRECORDED_CROPS`), ``normaliser`` (JSON of
`data.Normaliser`), ``training`` (JSON: seed, command, epochs, dataset, ...) and ``tensors_sha256`` (the
digest of the tensors, `tensors_digest`). safetensors holds no code, so loading a file from elsewhere
executes nothing. `load_checkpoint` checks the file and names what is wrong: missing, truncated / not
safetensors, another format, unknown architecture, an incomplete normaliser, tensors that do not match
the architecture, are not finite or do not match their digest (a file changed after it was written).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from pathlib import Path

import torch
from torch import nn

from icub_drake.io import write_atomic

from .data import Normaliser
from .networks import ARCHS, Arch

FORMAT = "icub_drake.perception.checkpoint/1"
# The crop of checkpoints written before the crop was recorded in the file (the default crop of then).
UNRECORDED_CROPS = {"paper": None, "default": (96, 104, 104, 176)}


class CheckpointError(ValueError):
    """A checkpoint file that cannot be used, with the reason."""


def save_checkpoint(path, model: nn.Module, arch: Arch, normaliser: Normaliser, training: dict) -> Path:
    """Write model weights and metadata to `path` (safetensors), atomically."""
    from safetensors.torch import save

    tensors = {k: v.detach().to("cpu").contiguous() for k, v in model.state_dict().items()}
    meta = {"format": FORMAT, "arch": arch.name, "crop": json.dumps(arch.crop), "normaliser": json.dumps(normaliser.to_dict()),
            "training": json.dumps(training), "tensors_sha256": tensors_digest(tensors)}
    return write_atomic(path, save(tensors, metadata=meta))


def tensors_digest(tensors: dict) -> str:
    """sha256 over the tensors' names, dtypes, shapes and bytes, in name order."""
    h = hashlib.sha256()
    for name in sorted(tensors):
        t = tensors[name].detach().to("cpu").contiguous()
        h.update(f"{name}|{t.dtype}|{tuple(t.shape)}|".encode())
        h.update(t.reshape(-1).view(torch.uint8).numpy().tobytes() if t.numel() else b"")
    return h.hexdigest()


def add_digest(path) -> Path:
    """Rewrite a checkpoint written before digests with its `tensors_sha256` added (tensors unchanged)."""
    from safetensors.torch import save

    weights, _ = _read(path, tensors=True)
    from safetensors import safe_open

    with safe_open(str(path), framework="pt") as f:
        meta = dict(f.metadata() or {})
    meta["tensors_sha256"] = tensors_digest(weights)
    return write_atomic(path, save(weights, metadata=meta))


def read_metadata(path) -> dict:
    """The checkpoint's metadata (format, arch, normaliser, training as parsed JSON), weights unread."""
    return _read(path, tensors=False)[1]


def _read(path, tensors: bool):
    from safetensors import SafetensorError
    from safetensors.torch import load

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"checkpoint {path} does not exist (expected a .safetensors file written by "
                                f"`icub-drake train`)")
    raw = path.read_bytes()
    try:
        from safetensors import safe_open

        with safe_open(str(path), framework="pt") as f:
            meta = f.metadata() or {}
        weights = load(raw) if tensors else None
    except (SafetensorError, OSError, ValueError, RuntimeError) as exc:
        raise CheckpointError(f"checkpoint {path} ({len(raw)} bytes) is truncated or not a safetensors file: {exc}") from exc
    if meta.get("format") != FORMAT:
        raise CheckpointError(f"checkpoint {path} has format {meta.get('format')!r}; expected {FORMAT!r}")
    if meta.get("arch") not in ARCHS:
        raise CheckpointError(f"checkpoint {path} has arch {meta.get('arch')!r}; expected one of {sorted(ARCHS)}")
    try:
        parsed = {"format": meta["format"], "arch": meta["arch"], "normaliser": json.loads(meta["normaliser"]),
                  "training": json.loads(meta.get("training", "{}"))}
        Normaliser.from_dict(parsed["normaliser"])
    except (KeyError, TypeError, ValueError) as exc:
        raise CheckpointError(f"checkpoint {path} has unreadable metadata ({exc}); expected a JSON normaliser "
                              f"with {list(Normaliser.__dataclass_fields__)}") from None
    parsed["crop"] = _read_crop(meta, path)
    if weights is not None:
        bad = [k for k, v in weights.items() if v.is_floating_point() and not torch.isfinite(v).all()]
        if bad:
            raise CheckpointError(f"checkpoint {path}: tensor {bad[0]!r} holds values that are not finite")
        digest = meta.get("tensors_sha256")
        if digest is not None and digest != tensors_digest(weights):
            raise CheckpointError(f"checkpoint {path}: its tensors do not match the tensors_sha256 in its metadata "
                                  f"(the file was changed after it was written)")
    return weights, parsed


def _read_crop(meta: dict, path) -> tuple[int, int, int, int] | None:
    """The crop a checkpoint was trained on: its ``crop`` metadata, or `UNRECORDED_CROPS` for its arch."""
    if "crop" not in meta:
        return UNRECORDED_CROPS[meta["arch"]]
    try:
        crop = json.loads(meta["crop"])
    except ValueError:
        crop = "not JSON"
    if crop is None:
        return None
    if isinstance(crop, list) and len(crop) == 4 and all(isinstance(v, int) and v >= 0 for v in crop) \
            and crop[2] > 0 and crop[3] > 0:
        return tuple(crop)
    raise CheckpointError(f"checkpoint {path} has crop {meta['crop']!r}; expected null or [top, left, height, width] "
                          f"of non-negative integers")


def load_checkpoint(path, device: str | torch.device = "cpu") -> tuple[nn.Module, Arch, Normaliser, dict]:
    """-> (model in eval mode on `device`, arch, normaliser, metadata). Raises CheckpointError naming the fault."""
    weights, meta = _read(path, tensors=True)
    arch = dataclasses.replace(ARCHS[meta["arch"]], crop=meta["crop"])
    model = arch.build()
    expected = model.state_dict()
    missing = sorted(set(expected) - set(weights))
    unexpected = sorted(set(weights) - set(expected))
    wrong = [f"{k} {tuple(weights[k].shape)} (expected {tuple(v.shape)})" for k, v in expected.items()
             if k in weights and weights[k].shape != v.shape]
    if missing or unexpected or wrong:
        raise CheckpointError(
            f"checkpoint {path} does not match arch {arch.name!r}: missing {missing[:5]}, unexpected "
            f"{unexpected[:5]}, wrong shapes {wrong[:5]}")
    model.load_state_dict(weights)
    return model.to(device).eval(), arch, Normaliser.from_dict(meta["normaliser"]), meta

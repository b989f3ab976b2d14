import json

import pytest
import torch

from icub_drake.perception.checkpoint import CheckpointError, load_checkpoint, read_metadata, save_checkpoint
from icub_drake.perception.networks import ARCHS, SharedTrunkNet


def test_round_trip_is_exact_and_keeps_metadata(tiny_ckpt, tmp_path):
    model, arch, norm, meta = load_checkpoint(tiny_ckpt)
    assert arch.name == "default" and meta["training"]["seed"] == 0 and meta["training"]["epochs"] == 1
    again = tmp_path / "again.safetensors"
    save_checkpoint(again, model, arch, norm, meta["training"])
    model2, _, norm2, meta2 = load_checkpoint(again)
    for (k, v), (k2, v2) in zip(model.state_dict().items(), model2.state_dict().items()):
        assert k == k2 and torch.equal(v, v2)
    assert norm2.to_dict() == norm.to_dict() and meta2 == meta
    assert read_metadata(again)["normaliser"] == norm.to_dict()


def test_missing_file_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"checkpoint .*nope.safetensors does not exist"):
        load_checkpoint(tmp_path / "nope.safetensors")


def test_truncated_file_is_named(tiny_ckpt, tmp_path):
    bad = tmp_path / "cut.safetensors"
    bad.write_bytes(tiny_ckpt.read_bytes()[:5000])
    with pytest.raises(CheckpointError, match=r"cut.safetensors \(5000 bytes\) is truncated or not a safetensors file"):
        load_checkpoint(bad)
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="truncated or not a safetensors file"):
        load_checkpoint(bad)


def test_mismatched_weights_and_metadata_are_named(tiny_ckpt, tmp_path):
    _, arch, norm, meta = load_checkpoint(tiny_ckpt)
    wrong = tmp_path / "wrong.safetensors"
    save_checkpoint(wrong, SharedTrunkNet(width=16), arch, norm, {})
    with pytest.raises(CheckpointError, match=r"does not match arch 'default'.*wrong shapes \['features.0.0.weight"):
        load_checkpoint(wrong)
    from safetensors.torch import save_file

    save_file({"x": torch.zeros(1)}, str(wrong), metadata={"format": "something else"})
    with pytest.raises(CheckpointError, match="has format 'something else'; expected 'icub_drake.perception"):
        load_checkpoint(wrong)
    save_file({"x": torch.zeros(1)}, str(wrong), metadata={"format": meta["format"], "arch": "resnet",
                                                          "normaliser": json.dumps(norm.to_dict())})
    with pytest.raises(CheckpointError, match=r"has arch 'resnet'; expected one of \['default', 'paper'\]"):
        load_checkpoint(wrong)
    assert set(ARCHS) == {"default", "paper"}

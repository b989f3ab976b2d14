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


def _rewrite(src, dst, change_weights=None, change_meta=None):
    from safetensors import safe_open
    from safetensors.torch import load, save_file

    weights = load(src.read_bytes())
    with safe_open(str(src), framework="pt") as f:
        meta = dict(f.metadata())
    if change_weights:
        change_weights(weights)
    if change_meta:
        change_meta(meta)
    save_file(weights, str(dst), metadata=meta)
    return dst


def test_a_checkpoint_changed_after_it_was_written_is_refused(tiny_ckpt, tmp_path):
    key = "features.0.0.weight"

    def flip(w):  # one weight changed by 0.01 %: finite and plausible, caught only by the digest
        w[key].view(-1)[7] = w[key].view(-1)[7] * 1.0001

    bad = _rewrite(tiny_ckpt, tmp_path / "flipped.safetensors", change_weights=flip)
    with pytest.raises(CheckpointError, match=r"flipped.safetensors: its tensors do not match the tensors_sha256"):
        load_checkpoint(bad)

    def nan(w):
        w[key].view(-1)[0] = float("nan")

    bad = _rewrite(tiny_ckpt, tmp_path / "nan.safetensors", change_weights=nan)
    with pytest.raises(CheckpointError, match=rf"nan.safetensors: tensor '{key}' holds values that are not finite"):
        load_checkpoint(bad)


@pytest.mark.parametrize("field, value, message", [
    ("pos_std", None, r"normaliser.pos_std is missing"),
    ("pos_std", [0.0] * 6, r"normaliser.pos_std is \[0.0, .*\]; expected 6 finite values > 0"),
    ("rgb_mean", [128.0, 128.0], r"normaliser.rgb_mean is \[128.0, 128.0\]; expected 3 finite values"),
])
def test_an_incomplete_normaliser_is_refused(tiny_ckpt, tmp_path, field, value, message):
    def change(meta):
        norm = json.loads(meta["normaliser"])
        norm[field] = value
        meta["normaliser"] = json.dumps(norm)

    bad = _rewrite(tiny_ckpt, tmp_path / "norm.safetensors", change_meta=change)
    with pytest.raises(CheckpointError, match=message):
        load_checkpoint(bad)
    with pytest.raises(CheckpointError, match=message):
        read_metadata(bad)


def test_the_shipped_checkpoint_carries_its_digest():
    from safetensors import safe_open

    from icub_drake.simulate import DEFAULT_CHECKPOINT

    with safe_open(str(DEFAULT_CHECKPOINT), framework="pt") as f:
        assert len(f.metadata()["tensors_sha256"]) == 64
    load_checkpoint(DEFAULT_CHECKPOINT)


def test_the_crop_a_network_was_trained_on_travels_with_it(tiny_ckpt, tmp_path):
    from icub_drake.perception.checkpoint import UNRECORDED_CROPS

    _, arch, _, meta = load_checkpoint(tiny_ckpt)
    assert arch.crop == ARCHS["default"].crop and meta["crop"] == ARCHS["default"].crop
    # A file from before the crop was recorded is read with the crop of then, not today's.
    old = _rewrite(tiny_ckpt, tmp_path / "old.safetensors", change_meta=lambda m: m.pop("crop"))
    assert load_checkpoint(old)[1].crop == UNRECORDED_CROPS["default"] != ARCHS["default"].crop
    for bad in ('[96, 104, 0, 192]', '"wide"', '[96, 104, 112]', "{"):
        f = _rewrite(tiny_ckpt, tmp_path / "bad.safetensors", change_meta=lambda m, b=bad: m.update(crop=b))
        with pytest.raises(CheckpointError, match=r"has crop .*; expected null or \[top, left, height, width\]"):
            load_checkpoint(f)

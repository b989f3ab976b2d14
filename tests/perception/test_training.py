import copy
import csv

import numpy as np
import pytest
import torch

from icub_drake.perception.checkpoint import load_checkpoint
from icub_drake.perception.training import CURVE_COLUMNS, augment, train


def _weights(path):
    return load_checkpoint(path)[0].state_dict()


def test_same_seed_same_weights_and_resume_equals_uninterrupted(tiny_data, tmp_path):
    a, b = tmp_path / "a.safetensors", tmp_path / "b.safetensors"
    ra = train(tiny_data, "default", a, epochs=2, seed=3, progress=False)
    assert ra["finished"] and ra["epochs"] == 2
    stop = train(tiny_data, "default", b, epochs=2, seed=3, progress=False, max_epochs_this_run=1)
    assert stop == {"finished": False, "epochs_done": 1} and not b.exists()
    train(tiny_data, "default", b, epochs=2, seed=3, progress=False)  # resumes from b.resume.pt
    wa, wb = _weights(a), _weights(b)
    assert all(torch.equal(wa[k], wb[k]) for k in wa)
    rows = list(csv.DictReader(open(tmp_path / "a.curve.csv")))
    assert [int(r["epoch"]) for r in rows] == [1, 2] and tuple(rows[0]) == CURVE_COLUMNS
    assert (tmp_path / "a.curve.png").read_bytes()[:4] == b"\x89PNG"
    c = tmp_path / "c.safetensors"
    train(tiny_data, "default", c, epochs=1, seed=4, progress=False)
    assert not torch.equal(_weights(c)["pos.weight"], wa["pos.weight"])


def test_resume_file_of_another_run_is_refused(tiny_data, tmp_path):
    out = tmp_path / "r.safetensors"
    train(tiny_data, "default", out, epochs=2, seed=0, progress=False, max_epochs_this_run=1)
    with pytest.raises(ValueError, match=r"r.resume.pt belongs to another run .*delete it or choose another --out"):
        train(tiny_data, "default", out, epochs=2, seed=1, progress=False)
    # The same arguments on another data set in the same place (a regenerated one) are another run too.
    other = copy.deepcopy(tiny_data)
    other.frames[0, 0, 0] += 0.01
    with pytest.raises(ValueError, match=r"belongs to another run .*\"data\": \"[0-9a-f]{64}\""):
        train(other, "default", out, epochs=2, seed=0, progress=False)


def test_a_training_removes_the_temporaries_a_killed_run_of_it_left(tiny_data, tmp_path):
    out = tmp_path / "k.safetensors"
    train(tiny_data, "default", out, epochs=2, seed=0, progress=False, max_epochs_this_run=1)
    # What a SIGKILL in the middle of write_atomic leaves: the hidden temporaries it never renamed.
    stale = [".k.resume.pt.a1b2c3.tmp", ".k.curve.csv.d4e5f6.tmp", ".k.curve.png.0x0x0x.tmp", ".k.safetensors.zz99.tmp"]
    others = [".other.resume.pt.a1b2c3.tmp", "k.notes.tmp"]  # not this run's: they stay
    for name in stale + others:
        (tmp_path / name).write_bytes(b"half written")
    assert train(tiny_data, "default", out, epochs=2, seed=0, progress=False)["finished"]
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")) == sorted(others)


@pytest.mark.parametrize("content", [b"", b"not a torch file", b"PK\x03\x04" + b"\x00" * 100])
def test_a_corrupt_resume_file_is_one_line_naming_it(tiny_data, tmp_path, content):
    out = tmp_path / "c.safetensors"
    (tmp_path / "c.resume.pt").write_bytes(content)
    with pytest.raises(ValueError, match=r"c.resume.pt cannot be read as a resume file \(.*\); delete it to start the run over"):
        train(tiny_data, "default", out, epochs=1, seed=0, progress=False)
    assert not out.exists()


def test_augmentation_is_photometric_only():
    x = torch.zeros(4, 3, 8, 8)
    x[:, :, 2, 5] = 200.0  # one bright pixel: it must stay the brightest, where it was
    y = augment(x, torch.Generator().manual_seed(0))
    assert y.shape == x.shape and float(y.min()) >= 0 and float(y.max()) <= 255
    flat = y.sum(1).view(4, -1).argmax(-1)
    assert flat.tolist() == [2 * 8 + 5] * 4
    assert not torch.equal(augment(x, torch.Generator().manual_seed(0)), augment(x, torch.Generator().manual_seed(1)))


@pytest.mark.slow
def test_paper_arch_trains_one_epoch_and_fits_its_task_head(tiny_data, tmp_path):
    out = tmp_path / "p.safetensors"
    r = train(tiny_data, "paper", out, epochs=1, seed=0, progress=False)
    model = load_checkpoint(out)[0]
    assert r["finished"] and np.isfinite(r["final_val"]["position_ame_m"])
    assert float(model.task_head.weight.abs().sum()) > 0  # fitted after training, not left at zero


def test_training_lowers_the_position_error_on_the_set_it_fits(tmp_path):
    """The frame error, measured by the evaluation (not by the loss the optimiser sees), falls over 20
    epochs on 48 synthetic images: a sign error in the loss or a detached gradient would not."""
    import csv

    from conftest import synthetic_data

    from icub_drake.perception.training import sidecar

    out = tmp_path / "fit.safetensors"
    train(synthetic_data(48, seed=1), "default", out, epochs=20, seed=0, progress=False, train_split="train",
          val_split="train")
    ame = [float(r["val_position_ame_m"]) for r in csv.DictReader(sidecar(out, ".curve.csv").open())]
    assert ame[-1] < 0.8 * ame[0], ame


@pytest.fixture(scope="module")
def trained(tiny_data, tmp_path_factory):
    """A checkpoint that has learnt the synthetic set a little (10 epochs)."""
    out = tmp_path_factory.mktemp("init") / "trained.safetensors"
    train(tiny_data, "default", out, epochs=10, seed=0, progress=False)
    return out


def _first_loss(out):
    from icub_drake.perception.training import sidecar

    return float(next(csv.DictReader(sidecar(out, ".curve.csv").open()))["train_loss"])


def test_init_fine_tunes_a_checkpoint_from_its_weights_crop_and_normaliser(tiny_data, trained, tmp_path):
    import dataclasses

    from conftest import synthetic_data

    from icub_drake.io import sha256_file
    from icub_drake.perception.checkpoint import read_metadata, save_checkpoint
    from icub_drake.perception.training import sidecar

    # From the weights: on the set it learnt, its first epoch starts where the checkpoint left off.
    scratch, tuned = tmp_path / "s.safetensors", tmp_path / "t.safetensors"
    train(tiny_data, "default", scratch, epochs=1, seed=1, progress=False)
    result = train(tiny_data, "default", tuned, epochs=1, seed=1, progress=False, init=trained)
    assert _first_loss(tuned) < 0.8 * _first_loss(scratch), (_first_loss(tuned), _first_loss(scratch))
    meta = read_metadata(tuned)
    assert meta["training"]["init_sha256"] == sha256_file(trained) == result["init_sha256"]
    assert meta["training"]["init"] == str(trained)
    # On another set of the same kind, with the checkpoint's normaliser (not one fitted to that set).
    new = synthetic_data(24, seed=5)
    scratch, tuned = tmp_path / "s5.safetensors", tmp_path / "t5.safetensors"
    train(new, "default", scratch, epochs=1, seed=1, progress=False)
    train(new, "default", tuned, epochs=1, seed=1, progress=False, init=trained)
    assert read_metadata(tuned)["normaliser"] == read_metadata(trained)["normaliser"] != read_metadata(scratch)["normaliser"]
    angle = [float(next(csv.DictReader(sidecar(p, ".curve.csv").open()))["val_angle_ame_rad"]) for p in (tuned, scratch)]
    assert angle[0] < 0.5 * angle[1], angle  # the synthetic frames' fixed headings, learnt already
    # A checkpoint of another crop (an older network's) is fine-tuned on that crop.
    model, arch, normaliser, old = load_checkpoint(trained)
    other = save_checkpoint(tmp_path / "o.safetensors", model, dataclasses.replace(arch, crop=(90, 100, 120, 200)),
                            normaliser, old["training"])
    train(tiny_data, "default", tmp_path / "c.safetensors", epochs=1, seed=1, progress=False, init=other)
    assert read_metadata(tmp_path / "c.safetensors")["crop"] == (90, 100, 120, 200)


def test_init_of_another_architecture_or_a_resume_from_another_start_is_refused(tiny_data, tiny_ckpt, tmp_path):
    with pytest.raises(ValueError, match=r"^--init \S*tiny.safetensors holds a 'default' network but --arch is 'paper'; "
                                         r"expected the same architecture"):
        train(tiny_data, "paper", tmp_path / "p.safetensors", epochs=1, progress=False, init=tiny_ckpt)
    out = tmp_path / "r.safetensors"
    train(tiny_data, "default", out, epochs=2, seed=0, progress=False, max_epochs_this_run=1)
    with pytest.raises(ValueError, match=r"r.resume.pt belongs to another run .*\"init_sha256\": \"[0-9a-f]{64}\""):
        train(tiny_data, "default", out, epochs=2, seed=0, progress=False, init=tiny_ckpt)

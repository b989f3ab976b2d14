"""A generated corpus of bad inputs, each refused by the command line before any work, in one line.

Families: scenario files (`--scenario`), dirt specs (`--dirt`), TP-GMM files (`--tpgmm`), estimator
checkpoints (`--ckpt`) and options. Each case asserts exit status 2, one line on stderr that names
the offending file, key or option, no traceback, and that nothing was written (no `--out` folder, no other
file beside the inputs). The loaders themselves are also driven by hypothesis with arbitrary data.
"""

from __future__ import annotations

import copy
import json
import math
import shutil

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from icub_drake.cli import main
from icub_drake.config import REPO_ROOT, ScenarioError, scenario_from_dict
from icub_drake.dirt.spec import DirtSpecError, dirt_from_dict

DEFAULT = yaml.safe_load((REPO_ROOT / "models" / "scenarios" / "default.yaml").read_text())
TPGMM = REPO_ROOT / "models" / "estimator" / "tpgmm.npz"
CHECKPOINT = REPO_ROOT / "models" / "estimator" / "default.safetensors"
NAN, INF = float("nan"), float("inf")


def _set(data: dict, key: str, value) -> dict:
    out = copy.deepcopy(data)
    *parents, last = key.split(".")
    node = out
    for part in parents:
        node = node[part]
    if value is _DELETE:
        del node[last]
    else:
        node[last] = value
    return out


_DELETE = object()

# (key, bad values): a scenario value each of these must be refused for, naming the key.
SCENARIO_VALUES = {
    "contact.time_step": [0.0, -0.002, NAN, INF, 10.0, "fast", [0.002]],
    "contact.sponge_hydroelastic_modulus": [0.0, -1e4, NAN, INF, "soft"],
    "contact.sponge_hunt_crossley_dissipation": [-1.0, NAN, INF],
    "contact.sponge_friction": [-0.5, NAN, INF, "grippy"],
    "contact.table_friction": [-0.3, NAN, INF],
    "contact.discrete_contact_approximation": ["magic", 3],
    "camera.width": [0, -320, 5, 100000, 320.5, "wide"],
    "camera.height": [0, -240, 100000],
    "camera.fx": [0.0, -219.0, NAN, INF],
    "camera.fy": [0.0, -220.0, NAN],
    "camera.cx": [-1.0, 400.0, NAN],
    "camera.cy": [-1.0, 300.0, NAN],
    "camera.k1": [NAN, INF],
    "camera.k2": [NAN, INF],
    "camera.near": [0.0, -0.02, NAN],
    "camera.far": [0.01, NAN],
    "camera.eyes_tilt_deg": [NAN, INF, 500.0, -40.0, 20.0],
    "camera.eyes_vergence_deg": [-5.0, 120.0],
    "camera.eyes_version_deg": [60.0, -55.0],
    "camera.forward_offset": [NAN, INF],
    "camera.distortion": ["yes", 2],
    "arm.kp": [[240.0] * 6, [-240.0] + [240.0] * 6, [NAN] * 7, "stiff"],
    "arm.kd": [[4.95] * 8, [-1.0] * 7, [NAN] * 7],
    "arm.home_deg": [[-95.0, 110.0, 0.0, 500.0, 0.0, 0.0, 0.0], [NAN] * 7, [0.0] * 3, [-500.0] + [0.0] * 6],
    "arm.joint_damping": [[-1.0] * 7, [1.0] * 3],
    "arm.gravity_compensation": ["sometimes"],
    "fixed_joints_deg.neck_pitch": [NAN, 500.0, "down"],
    "fixed_joints_deg.r_elbow": [10.0],
    "fixed_joints_deg.no_such_joint": [0.0],
    "table.xyz": [[-0.15, 0.0], [NAN, 0.0, -0.03], "here", [-0.15, 0.0, -0.045]],  # the last: below the bin's rim
    "table.model": ["models/urdf/no_such_table.urdf", 3],
    "bin.xyz": [[0.0], [-0.12, 0.18, -0.02]],
    "tool_model": ["nowhere/sponge.urdf"],
    "lentil_model": ["nowhere/lentil.urdf"],
    "robot": ["iCubNowhere", 7],
    "no_such_key": [1],
    "camera.no_such_key": [1],
}
SCENARIO_CASES = [(key, value) for key, values in SCENARIO_VALUES.items() for value in values]


def _one_line_refusal(capsys, argv, tmp_path, *words, expect_out=False):
    """Run the CLI; assert exit 2, one stderr line naming `words`, no traceback, nothing written."""
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own refusals
        code = exc.code
    err = capsys.readouterr().err.strip()
    assert code == 2, f"exit status {code}; stderr: {err}"
    lines = err.splitlines()
    assert "Traceback" not in err and (len(lines) == 1 or err.startswith("usage:")), err
    for word in words:
        assert word in err, f"{word!r} not named in: {err}"
    after = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    assert after == before, f"files written: {sorted(set(after) - set(before))}"
    return err


@pytest.mark.parametrize("key, value", SCENARIO_CASES, ids=[f"{k}={v!r}" for k, v in SCENARIO_CASES])
def test_a_bad_scenario_value_is_refused_naming_its_key(tmp_path, capsys, key, value):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(_set(DEFAULT, key, value)))
    name = key.split(".")[-1]
    _one_line_refusal(capsys, ["simulate", "--task", "wipe", "--scenario", str(path), "--out", str(tmp_path / "run")],
                      tmp_path, name)


@pytest.mark.parametrize("text, words", [
    ("", ["empty"]),
    ("{}", ["empty"]),
    ("- a\n- b\n", ["mapping"]),
    ("name: [unclosed\n", ["not valid YAML"]),
    ("name: default\nname: again\n", ["appears twice"]),
    ("contact:\n  time_step: 0.002\n  time_step: 0.001\n", ["appears twice"]),
    ("\x00\x01\x02binary", ["bad.yaml"]),
    ("contact: 3\n", ["contact"]),
    ("arm: [1, 2]\n", ["arm"]),
])
def test_a_malformed_scenario_file_is_refused(tmp_path, capsys, text, words):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    _one_line_refusal(capsys, ["simulate", "--task", "wipe", "--scenario", str(path), "--out", str(tmp_path / "run")],
                      tmp_path, *words)


def test_a_scenario_that_is_a_directory_or_missing_is_refused(tmp_path, capsys):
    (tmp_path / "dir.yaml").mkdir()
    for target in (tmp_path / "dir.yaml", tmp_path / "missing.yaml", "no_such_scenario"):
        _one_line_refusal(capsys, ["simulate", "--task", "wipe", "--scenario", str(target), "--out",
                                   str(tmp_path / "run")], tmp_path, "scenario")


# --- dirt specs ---------------------------------------------------------------------------------------------

LENTILS = [[-0.22, 0.10], [-0.24, 0.14], [-0.20, 0.18]]
STROKES = [[[-0.23, 0.11], [-0.22, 0.13], [-0.21, 0.15]]]
DIRT_CASES = [
    ({"lentils": LENTILS}, "task"),
    ({"task": "mop", "lentils": LENTILS}, "task"),
    ({"task": 3, "lentils": LENTILS}, "task"),
    ({"task": "sweep"}, "lentils"),
    ({"task": "sweep", "lentils": []}, "lentils"),
    ({"task": "sweep", "lentils": "many"}, "lentils"),
    ({"task": "sweep", "lentils": [[-0.22]]}, "lentils"),
    ({"task": "sweep", "lentils": [[-0.22, 0.1, 0.0, 1.0]]}, "lentils"),
    ({"task": "sweep", "lentils": [[NAN, 0.1]]}, "lentils"),
    ({"task": "sweep", "lentils": [[-0.22, INF]]}, "lentils"),
    ({"task": "sweep", "lentils": [["a", "b"]]}, "lentils"),
    ({"task": "sweep", "lentils": [[-0.9, 0.1]]}, "lentils"),
    ({"task": "sweep", "lentils": [[-0.22, 0.9]]}, "lentils"),
    ({"task": "sweep", "lentils": [[0.5, 0.1]]}, "lentils"),
    ({"task": "sweep", "lentils": [[-0.22, 0.10]] * 5}, "lentils"),
    ({"task": "sweep", "lentils": [[-0.22, 0.10], [-0.221, 0.101]]}, "lentils"),
    ({"task": "sweep", "lentils": [[-0.28 + 0.006 * (i % 20), 0.03 + 0.006 * (i // 20)] for i in range(200)]}, "lentils"),
    ({"task": "sweep", "lentils": LENTILS, "colour": "brown"}, "colour"),
    ({"task": "sweep", "lentils": LENTILS, "scribble": {"strokes": STROKES, "width": 0.006}}, "scribble"),
    ({"task": "wipe"}, "scribble"),
    ({"task": "wipe", "scribble": []}, "scribble"),
    ({"task": "wipe", "scribble": {"width": 0.006}}, "strokes"),
    ({"task": "wipe", "scribble": {"strokes": [], "width": 0.006}}, "strokes"),
    ({"task": "wipe", "scribble": {"strokes": [[[-0.23, 0.11]]], "width": 0.006}}, "strokes"),
    ({"task": "wipe", "scribble": {"strokes": [[[NAN, 0.11], [-0.22, 0.13]]], "width": 0.006}}, "strokes"),
    ({"task": "wipe", "scribble": {"strokes": [[[-0.9, 0.11], [-0.22, 0.13]]], "width": 0.006}}, "strokes"),
    ({"task": "wipe", "scribble": {"strokes": "zigzag", "width": 0.006}}, "strokes"),
    ({"task": "wipe", "scribble": {"strokes": STROKES, "width": 0.0}}, "width"),
    ({"task": "wipe", "scribble": {"strokes": STROKES, "width": -0.006}}, "width"),
    ({"task": "wipe", "scribble": {"strokes": STROKES, "width": NAN}}, "width"),
    ({"task": "wipe", "scribble": {"strokes": STROKES, "width": 2.0}}, "width"),
    ({"task": "wipe", "scribble": {"strokes": STROKES, "width": "thin"}}, "width"),
    ({"task": "wipe", "scribble": {"strokes": STROKES, "width": 0.006, "amount": 0.0}}, "amount"),
    ({"task": "wipe", "scribble": {"strokes": STROKES, "width": 0.006, "amount": 1e-300}}, "amount"),
    ({"task": "wipe", "scribble": {"strokes": STROKES, "width": 0.006, "amount": 2.0}}, "amount"),
    ({"task": "wipe", "scribble": {"strokes": STROKES, "width": 0.006, "amount": NAN}}, "amount"),
    ({"task": "wipe", "scribble": {"strokes": STROKES, "width": 0.006, "amount": "half"}}, "amount"),
    ({"task": "wipe", "scribble": {"strokes": STROKES, "width": 0.006, "amount": True}}, "amount"),
    ({"task": "wipe", "scribble": {"strokes": STROKES, "width": 0.006, "ink": "red"}}, "ink"),
    ({"task": "wipe", "scribble": {"strokes": STROKES, "width": 0.006}, "lentils": LENTILS}, "lentils"),
    ({"task": "wipe", "scribble": {"strokes": [[[-0.23, 0.11], [-0.22, 0.13]]] * 20001, "width": 0.006}}, "strokes"),
]


@pytest.mark.parametrize("spec, word", DIRT_CASES, ids=[f"dirt{i}-{w}" for i, (_, w) in enumerate(DIRT_CASES)])
def test_a_bad_dirt_spec_is_refused_naming_its_key(tmp_path, capsys, spec, word):
    path = tmp_path / "dirt.json"
    path.write_text(json.dumps(spec))
    task = spec.get("task") if spec.get("task") in ("wipe", "sweep") else "sweep"
    _one_line_refusal(capsys, ["simulate", "--task", task, "--dirt", str(path), "--out", str(tmp_path / "run")],
                      tmp_path, word)


@pytest.mark.parametrize("content, word", [
    (b"", "dirt.json"),
    (b"{not json", "dirt.json"),
    (b"[1, 2, 3]", "dirt.json"),
    (b"\xff\xfe\x00binary", "dirt.json"),
    (b"[" * 100000 + b"]" * 100000, "dirt.json"),
    (json.dumps({"task": "sweep", "lentils": LENTILS}).encode(), "wipe"),  # a sweep spec given to --task wipe
])
def test_a_malformed_dirt_file_is_refused(tmp_path, capsys, content, word):
    path = tmp_path / "dirt.json"
    path.write_bytes(content)
    _one_line_refusal(capsys, ["simulate", "--task", "wipe", "--dirt", str(path), "--out", str(tmp_path / "run")],
                      tmp_path, word)


def test_a_dirt_spec_that_is_a_directory_or_missing_is_refused(tmp_path, capsys):
    (tmp_path / "dir.json").mkdir()
    for target in (tmp_path / "dir.json", tmp_path / "missing.json"):
        _one_line_refusal(capsys, ["simulate", "--task", "sweep", "--dirt", str(target), "--out", str(tmp_path / "run")],
                          tmp_path, target.name)


# --- model files ----------------------------------------------------------------------------------------------

def _tpgmm_variant(name: str) -> dict:
    with np.load(TPGMM) as data:
        arrays = {k: data[k] for k in data.files}
    priors = arrays["sweep_priors"]
    if name == "negative prior":
        arrays["sweep_priors"] = np.r_[-priors[0], priors[1:]]
    elif name == "zero priors":
        arrays["sweep_priors"] = np.zeros_like(priors)
    elif name == "priors not summing to 1":
        arrays["sweep_priors"] = 2 * priors
    elif name == "nan prior":
        arrays["sweep_priors"] = np.r_[np.nan, priors[1:]]
    elif name == "asymmetric covariance":
        c = arrays["sweep_covariances"].copy()
        c[0, 0, 0, 1] += 1.0
        arrays["sweep_covariances"] = c
    elif name == "indefinite covariance":
        c = arrays["sweep_covariances"].copy()
        c[0, 0] = -np.eye(4)
        arrays["sweep_covariances"] = c
    elif name == "means of the wrong shape":
        arrays["sweep_means"] = arrays["sweep_means"][:, :, :3]
    elif name == "covariances of the wrong shape":
        arrays["sweep_covariances"] = arrays["sweep_covariances"][:2]
    elif name == "priors and means disagree":
        arrays["sweep_priors"] = np.full(4, 0.25)
    elif name == "missing covariances":
        del arrays["sweep_covariances"]
    elif name == "text arrays":
        arrays["sweep_priors"] = np.array(["a"] * len(priors))
    elif name == "vector frame_z":
        arrays["frame_z"] = np.array([-0.03, -0.03])
    elif name == "nan frame_z":
        arrays["frame_z"] = np.array(np.nan)
    elif name == "infinite means":
        m = arrays["sweep_means"].copy()
        m[0, 0, 1] = np.inf
        arrays["sweep_means"] = m
    elif name == "complex means":
        arrays["sweep_means"] = arrays["sweep_means"] + 1j
    elif name == "numeral priors":
        arrays["sweep_priors"] = priors.astype(str)
    elif name == "misspelt array":
        arrays["sweep_prior"] = priors
    return arrays


TPGMM_CASES = ["negative prior", "zero priors", "priors not summing to 1", "nan prior", "asymmetric covariance",
               "indefinite covariance", "means of the wrong shape", "covariances of the wrong shape",
               "priors and means disagree", "missing covariances", "text arrays", "vector frame_z", "nan frame_z",
               "infinite means", "complex means", "numeral priors", "misspelt array"]


@pytest.mark.parametrize("name", TPGMM_CASES)
def test_a_bad_tpgmm_file_is_refused_naming_the_file(tmp_path, capsys, name):
    path = tmp_path / "bad.npz"
    np.savez(path, **_tpgmm_variant(name))
    _one_line_refusal(capsys, ["simulate", "--task", "sweep", "--frames", "truth", "--tpgmm", str(path), "--out",
                               str(tmp_path / "run")], tmp_path, "bad.npz")


@pytest.mark.parametrize("content", [b"", b"PK\x03\x04 not really a zip", b"\x00" * 64], ids=["empty", "fake zip", "zeros"])
def test_an_unreadable_tpgmm_file_is_refused(tmp_path, capsys, content):
    path = tmp_path / "bad.npz"
    path.write_bytes(content)
    _one_line_refusal(capsys, ["simulate", "--task", "sweep", "--frames", "truth", "--tpgmm", str(path), "--out",
                               str(tmp_path / "run")], tmp_path, "bad.npz")


def _checkpoint_variant(tmp_path, name: str):
    from safetensors import safe_open
    from safetensors.numpy import load_file, save_file

    with safe_open(str(CHECKPOINT), "np") as f:
        metadata = dict(f.metadata())
    tensors = load_file(str(CHECKPOINT))
    first = sorted(tensors)[0]
    if name == "nan weights":
        tensors[first] = np.full_like(tensors[first], np.nan)
    elif name == "flipped weights":
        tensors[first] = tensors[first] * 1e30
    elif name == "missing tensor":
        del tensors[first]
    elif name == "no metadata":
        metadata = {}
    elif name == "bad crop":
        metadata["crop"] = "[1, 2]"
    elif name == "bad normaliser":
        for key in [k for k in metadata if "norm" in k.lower()]:
            metadata[key] = "null"
    path = tmp_path / "bad.safetensors"
    save_file(tensors, str(path), metadata=metadata)
    return path


@pytest.mark.parametrize("name", ["nan weights", "flipped weights", "missing tensor", "no metadata", "bad crop",
                                  "bad normaliser"])
def test_a_bad_checkpoint_is_refused_naming_the_file(tmp_path, capsys, name):
    path = _checkpoint_variant(tmp_path, name)
    _one_line_refusal(capsys, ["simulate", "--task", "wipe", "--ckpt", str(path), "--out", str(tmp_path / "run")],
                      tmp_path, "bad.safetensors")


@pytest.mark.parametrize("content", [b"", b"\x08\x00\x00\x00\x00\x00\x00\x00{}", b"garbage" * 10],
                         ids=["empty", "header only", "garbage"])
def test_an_unreadable_checkpoint_is_refused(tmp_path, capsys, content):
    path = tmp_path / "bad.safetensors"
    path.write_bytes(content)
    _one_line_refusal(capsys, ["simulate", "--task", "wipe", "--ckpt", str(path), "--out", str(tmp_path / "run")],
                      tmp_path, "bad.safetensors")


# --- options ----------------------------------------------------------------------------------------------------

OPTION_CASES = [
    (["simulate", "--task", "mop"], "--task"),
    (["simulate", "--task", "wipe", "--passes", "0"], "--passes"),
    (["simulate", "--task", "wipe", "--passes", "many"], "--passes"),
    (["simulate", "--task", "wipe", "--seed", "abc"], "--seed"),
    (["simulate", "--task", "wipe", "--frames", "oracle"], "--frames"),
    (["simulate", "--task", "wipe", "--ckpt", "nowhere.safetensors"], "nowhere.safetensors"),
    (["simulate", "--task", "wipe", "--tpgmm", "nowhere.npz"], "nowhere.npz"),
    (["evaluate", "--task", "wipe", "--episodes", "0"], "--episodes"),
    (["evaluate", "--task", "wipe", "--episodes", "-3"], "--episodes"),
    (["evaluate", "--task", "wipe", "--episodes", "2", "--workers", "0"], "--workers"),
    (["evaluate", "--task", "wipe", "--episodes", "2", "--conditions", "oracle"], "oracle"),
    (["evaluate", "--task", "wipe", "--episodes", "2", "--conditions", ""], "--conditions"),
    (["evaluate", "--task", "mop", "--episodes", "2"], "--task"),
    (["evaluate", "--task", "wipe", "--episodes", "2", "--passes", "0"], "--passes"),
    (["evaluate", "--task", "wipe", "--episodes", "2", "--episode-timeout", "0"], "--episode-timeout"),
    (["evaluate", "--task", "wipe", "--episodes", "2", "--ckpt", "nowhere.safetensors"], "nowhere.safetensors"),
    (["evaluate", "--task", "wipe", "--episodes", "3", "--seed-start", str(2**32 - 2)], "--seed-start"),  # last seed 2**32
    (["train", "--dataset", "nowhere", "--arch", "default", "--out", "net.safetensors"], "nowhere"),
    (["train", "--dataset", "nowhere", "--arch", "resnet", "--out", "net.safetensors"], "--arch"),
    (["train", "--dataset", "nowhere", "--arch", "default", "--out", "net.pt"], "--out"),
    (["train", "--dataset", "nowhere", "--out", "net.safetensors", "--device", "tpu"], "tpu"),
    (["train", "--dataset", "nowhere", "--out", "net.safetensors", "--threads", "0"], "--threads"),
    (["train", "--dataset", "nowhere", "--out", "net.safetensors", "--epochs", "0"], "--epochs"),
    (["evaluate-estimator", "--dataset", "nowhere", "--ckpt", "nowhere.safetensors"], "nowhere.safetensors"),
    (["demos", "--count", "0"], "--count"),
    (["demos", "--count", "-5"], "--count"),
    (["demos", "--count", "10", "--workers", "0"], "--workers"),
    (["evaluate-estimator", "--dataset", "nowhere", "--split", "test", "--ckpt", str(CHECKPOINT)], "nowhere"),
    (["summarise", "nowhere"], "nowhere"),
    (["overlay", "--dataset", "nowhere", "--index", "0"], "nowhere"),
]


@pytest.mark.parametrize("argv, word", OPTION_CASES, ids=[" ".join(a[:1] + a[-2:]) for a, _ in OPTION_CASES])
def test_a_bad_option_is_refused_naming_it(tmp_path, capsys, argv, word):
    argv = [str(tmp_path / a) if a.startswith("net.") else a for a in argv]  # train's --out, inside tmp_path
    needs_out = argv[0] in ("simulate", "evaluate", "demos", "overlay") and "--out" not in argv
    out = ["--out", str(tmp_path / ("out.png" if argv[0] == "overlay" else "out"))] if needs_out else []
    _one_line_refusal(capsys, [*argv, *out], tmp_path, word)


# Seeds and pass counts out of range: argparse's one line (exit 2, also under --debug), naming the option and the
# range expected, before any work.
RANGE_CASES = [
    (["simulate", "--task", "wipe", "--passes", "99"], ["--passes", "at most 6"]),
    (["evaluate", "--task", "wipe", "--episodes", "2", "--passes", "7"], ["--passes", "at most 6"]),
    (["demo", "--passes", "99"], ["--passes", "at most 6"]),
    (["simulate", "--task", "wipe", "--seed", "-1"], ["--seed", "2**32 - 1"]),
    (["simulate", "--task", "wipe", "--seed", str(2**32)], ["--seed", "2**32 - 1"]),
    (["evaluate", "--task", "wipe", "--episodes", "2", "--seed-start", "-1"], ["--seed-start", "2**32 - 1"]),
    (["evaluate", "--task", "wipe", "--episodes", "2", "--seed-start", str(2**32)], ["--seed-start", "2**32 - 1"]),
    (["demos", "--count", "10", "--seed", "-1"], ["--seed", "2**32 - 1"]),
    (["train", "--dataset", "nowhere", "--out", "net.safetensors", "--seed", "-1"], ["--seed", "2**32 - 1"]),
    (["tpgmm-study", "--synthetic", "--seed", "-1"], ["--seed", "2**32 - 1"]),
    (["evaluate-estimator", "--dataset", "nowhere", "--ckpt", str(CHECKPOINT), "--tpgmm-seed", "-1"],
     ["--tpgmm-seed", "2**32 - 1"]),
    (["dagger-looks", "--task", "sweep", "--seeds", "-1"], ["--seeds"]),
    (["dagger-looks", "--task", "sweep", "--seeds", f"0-{2**32}"], ["--seeds"]),
    (["dagger-set", "--dataset", "nowhere", "--hold-out", str(2**32)], ["--hold-out"]),
]


@pytest.mark.parametrize("debug", [[], ["--debug"]], ids=["", "debug"])
@pytest.mark.parametrize("argv, words", RANGE_CASES, ids=[" ".join(a[:1] + a[-2:]) for a, _ in RANGE_CASES])
def test_a_seed_or_pass_count_out_of_range_is_refused_naming_the_option(tmp_path, capsys, argv, words, debug):
    argv = [str(tmp_path / a) if a.startswith("net.") else a for a in argv]
    out = [] if argv[0] == "train" else ["--out", str(tmp_path / "out")]
    _one_line_refusal(capsys, [*argv, *debug, *out], tmp_path, *words)


def test_the_corpus_has_at_least_150_cases():
    n = (len(SCENARIO_CASES) + 9 + 3 + len(DIRT_CASES) + 6 + 2 + len(TPGMM_CASES) + 3 + 6 + 3 + len(OPTION_CASES)
         + len(RANGE_CASES))
    assert n >= 150, n


# --- the loaders under arbitrary data ---------------------------------------------------------------------------

JSON = st.recursive(st.none() | st.booleans() | st.floats(allow_nan=True) | st.integers() | st.text(max_size=8),
                    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4),
                    max_leaves=20)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.dictionaries(st.sampled_from(["task", "lentils", "scribble", "binned", "meta", "x"]), JSON, max_size=4))
def test_the_dirt_loader_either_accepts_or_refuses_with_a_dirt_spec_error(data):
    try:
        spec = dirt_from_dict(data)
    except DirtSpecError:
        return
    assert spec.task in ("wipe", "sweep")


def _mutations():
    keys = [f"{section}.{key}" for section in ("camera", "contact") for key in DEFAULT[section]] + ["arm.kp", "arm.home_deg",
                                                                                                       "table.xyz", "name"]
    return st.tuples(st.sampled_from(keys), JSON)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_mutations())
def test_the_scenario_loader_either_accepts_or_refuses_with_a_scenario_error(mutation):
    key, value = mutation
    data = _set(DEFAULT, key, value)
    try:
        scenario = scenario_from_dict(data)
    except ScenarioError:
        return
    assert all(math.isfinite(v) for v in (scenario.contact.time_step, scenario.camera.fx))

"""The TP-GMM file loader refuses a model GMR cannot use, naming the file, the array and what was expected."""

import numpy as np
import pytest

from icub_drake.config import REPO_ROOT
from icub_drake.learning.model_io import load_tp_gmms

SHIPPED = REPO_ROOT / "models" / "estimator" / "tpgmm.npz"


def shipped_arrays() -> dict:
    with np.load(SHIPPED) as data:
        return {k: data[k].copy() for k in data.files}


def test_the_shipped_file_loads():
    models, frame_z = load_tp_gmms(SHIPPED)
    assert sorted(models) == ["sweep", "wipe"] and frame_z == pytest.approx(-0.03, abs=1e-3)


def _negative_prior(a):
    a["sweep_priors"][0] = -a["sweep_priors"][0]


def _unnormalised(a):
    a["wipe_priors"] = a["wipe_priors"] * 2


def _indefinite(a):
    a["sweep_covariances"][1, 2] = -np.eye(4)


def _asymmetric(a):
    a["sweep_covariances"][0, 0, 0, 1] += 1.0


def _three_dims(a):
    a["wipe_means"] = a["wipe_means"][..., :3]


def _vector_frame_z(a):
    a["frame_z"] = np.array([-0.03, -0.03])


def _nan_mean(a):
    a["wipe_means"][0, 0, 1] = np.nan


def _missing(a):
    del a["sweep_covariances"]


def _complex_means(a):
    a["wipe_means"] = a["wipe_means"] + 0j  # np.asarray(..., float) would drop the imaginary part silently


def _numerals(a):
    a["sweep_priors"] = a["sweep_priors"].astype(str)  # "0.2": float() reads it


def _boolean_frame_z(a):
    a["frame_z"] = np.array(True)


def _integer_covariances(a):
    a["sweep_covariances"] = np.round(a["sweep_covariances"] * 1e4).astype(np.int64)


def _float_demos(a):
    a["wipe_demos"] = a["wipe_demos"].astype(float)


def _matrix_demos(a):
    a["wipe_demos"] = a["wipe_demos"].reshape(2, -1)


def _negative_demo(a):
    a["sweep_demos"][3] = -1


def _unknown_array(a):
    a["sweep_prior"] = a["sweep_priors"]  # a misspelt name: the file was not written by this format


def _nan_covariance(a):
    a["sweep_covariances"][2, 1, 3, 3] = np.nan


def _ill_conditioned(a):
    a["wipe_covariances"][0, 4] = np.diag([1.0, 1.0, 1.0, 1e-14])


def _refused(tmp_path, corrupt, message):
    """The shipped models, corrupted by `corrupt`, saved and loaded: refused with `message`, naming the file."""
    arrays = shipped_arrays()
    corrupt(arrays)
    path = tmp_path / "bad.npz"
    np.savez(path, **arrays)
    with pytest.raises(ValueError, match=message) as error:
        load_tp_gmms(path)
    assert str(error.value).startswith(f"TP-GMM file {path}")


@pytest.mark.parametrize("corrupt, message", [
    (_complex_means, r"wipe_means has dtype complex128; expected floating-point numbers"),
    (_numerals, r"sweep_priors has dtype <U\d+; expected floating-point numbers"),
    (_boolean_frame_z, r"frame_z has dtype bool; expected floating-point numbers"),
    (_integer_covariances, r"sweep_covariances has dtype int64; expected floating-point numbers"),
    (_float_demos, r"wipe_demos has dtype float64; expected integer demo indices"),
    (_matrix_demos, r"wipe_demos has shape \(2, 35\); expected a vector of demo indices"),
    (_negative_demo, r"sweep_demos holds -1; expected demo indices >= 0"),
    (_unknown_array, r"holds an array 'sweep_prior'; expected only <task>_priors, <task>_means"),
    (_nan_covariance, r"sweep holds non-finite values: sweep_covariances\[2, 1, 3, 3\] is nan; expected finite"),
    (_ill_conditioned, r"wipe_covariances\[0, 4\] has condition number 1e\+14; expected one below 1e\+12"),
])
def test_an_array_of_another_dtype_shape_or_name_is_refused_naming_it(tmp_path, corrupt, message):
    _refused(tmp_path, corrupt, message)


@pytest.mark.parametrize("corrupt, message", [
    (_negative_prior, r"sweep_priors are \[-.*\]; expected positive weights summing to 1"),
    (_unnormalised, r"wipe_priors are .*; expected positive weights summing to 1"),
    (_indefinite, r"sweep_covariances\[1, 2\] is not positive definite \(eigenvalues \[-1\.0"),
    (_asymmetric, r"sweep_covariances\[0, 0\] is not symmetric"),
    (_three_dims, r"wipe_means has shape \(4, 5, 3\); expected \(4 frames, components, 4 dims\)"),
    (_vector_frame_z, r"frame_z is \[-0\.03 -0\.03\] \(shape \(2,\)\); expected one finite height in metres"),
    (_nan_mean, r"wipe holds non-finite values"),
    (_missing, r"lacks 'sweep_covariances'"),
])
def test_a_model_gmr_cannot_use_is_refused_naming_the_array(tmp_path, corrupt, message):
    _refused(tmp_path, corrupt, message)

import numpy as np
import pytest
import torch

from icub_drake.perception import BlankImageError, EstimatorOutputError, load_estimator


@pytest.fixture(scope="module")
def estimator(tiny_ckpt):
    return load_estimator(tiny_ckpt)


def test_returns_task_and_finite_frames_matching_predict(estimator, tiny_data):
    task, frames = estimator(tiny_data.images[0])
    assert task in ("wipe", "sweep") and frames.shape == (3, 3) and np.isfinite(frames).all()
    assert np.all(np.abs(frames[:, 2]) <= np.pi)
    batch = estimator.predict(tiny_data.images[:3])
    np.testing.assert_allclose(batch["frames"][0], frames, atol=1e-6)
    assert batch["fc2"].shape == (3, 128) and batch["task_prob"].shape == (3, 2)


@pytest.mark.parametrize("image, message", [
    (np.zeros((480, 640, 3), np.uint8), r"image has shape \(480, 640, 3\); expected \(240, 320, 3\)"),
    (np.zeros((240, 320, 4), np.uint8), r"image has shape \(240, 320, 4\); expected \(240, 320, 3\)"),
    (np.zeros((240, 320, 3), np.float32), "image has dtype float32; expected uint8"),
    ([[0]], "image is a list; expected a numpy array"),
])
def test_wrong_image_is_a_value_error_naming_it(estimator, image, message):
    with pytest.raises(ValueError, match=message):
        estimator(image)


def test_all_black_image_is_refused(estimator):
    with pytest.raises(BlankImageError, match="image is blank .* of 0\\); expected the right-eye view"):
        estimator(np.zeros((240, 320, 3), np.uint8))
    assert issubclass(BlankImageError, ValueError)


def test_nan_output_is_an_error(tiny_ckpt, tiny_data):
    est = load_estimator(tiny_ckpt)
    with torch.no_grad():
        est.model.pos.weight.fill_(float("nan"))
    with pytest.raises(EstimatorOutputError, match="output is not finite"):
        est(tiny_data.images[0])

import numpy as np
import pytest

from icub_drake.perception.data import (FrameData, Normaliser, decode_targets, encode_targets, joined, paper_splits,
                                        prepare_images)


def test_encode_decode_round_trip_wraps_angles():
    frames = np.array([[[-0.2, 0.1, 0.5], [-0.25, 0.2, -3.0], [-0.21, 0.05, np.pi]]])
    pos, ang = encode_targets(frames)
    np.testing.assert_allclose(pos, [[-0.2, 0.1, -0.25, 0.2, -0.21, 0.05]])
    np.testing.assert_allclose(ang[0, :2], [np.sin(0.5), np.cos(0.5)])
    back = decode_targets(pos, 7.0 * ang)  # any positive scale of (sin, cos) gives the same angle
    np.testing.assert_allclose(back, frames, atol=1e-12)


def test_normaliser_round_trip_and_isotropic_scale(tiny_data):
    x = prepare_images(tiny_data.images, (160, 96), (96, 104, 104, 176))
    norm = Normaliser.fit(x, tiny_data.frames, isotropic=True, normalise_angles=False)
    assert np.all(norm.pos_std == norm.pos_std[0])  # one scale: a normalised distance is a distance in metres
    np.testing.assert_allclose(norm.ang_mean, 0)
    np.testing.assert_allclose(norm.ang_std, 1)
    pos, ang = norm.targets(tiny_data.frames)
    np.testing.assert_allclose(norm.frames(pos.double().numpy(), ang.double().numpy()), tiny_data.frames, atol=1e-6)
    assert Normaliser.from_dict(norm.to_dict()).to_dict() == norm.to_dict()
    np.testing.assert_allclose(norm.rgb_mean, x.double().mean((0, 2, 3)).numpy())


def test_prepare_images_crops_then_resizes():
    img = np.zeros((1, 240, 320, 3), np.uint8)
    img[0, 96:200, 104:280] = 255  # exactly the default crop
    x = prepare_images(img, (160, 96), (96, 104, 104, 176))
    assert x.shape == (1, 3, 96, 160) and x.dtype.is_floating_point is False
    assert int(x.min()) == 255
    assert prepare_images(img, (227, 227)).shape == (1, 3, 227, 227)


def test_paper_splits_have_the_papers_sizes():
    s = paper_splits(np.arange(1000) % 2)
    assert {k: len(v) for k, v in s.items()} == {"train": 700, "test": 300, "fit": 500, "val": 200}
    assert not set(s["train"]) & set(s["test"]) and set(s["fit"]) | set(s["val"]) == set(s["train"])


def test_frame_data_names_bad_arrays():
    with pytest.raises(ValueError, match=r"images have shape \(2, 240, 320\).*expected \(N, 240, 320, 3\) uint8"):
        FrameData(np.zeros((2, 240, 320), np.uint8), [0, 1], np.zeros((2, 3, 3)))
    with pytest.raises(ValueError, match=r"tasks must have shape \(2,\) with values 0 \(wipe\) or 1"):
        FrameData(np.zeros((2, 240, 320, 3), np.uint8), [0, 2], np.zeros((2, 3, 3)))
    with pytest.raises(ValueError, match="split 'test' not in the dataset"):
        FrameData(np.zeros((2, 240, 320, 3), np.uint8), [0, 1], np.zeros((2, 3, 3))).split("test")


def test_joined_data_sets_keep_each_ones_splits_moved_by_the_ones_before(tiny_data):
    half = FrameData(tiny_data.images[:10], tiny_data.tasks[:10], tiny_data.frames[:10], tiny_data.trajectories[:10],
                     {"fit": np.arange(6), "val": np.arange(6, 10)})
    other = FrameData(tiny_data.images[10:15], tiny_data.tasks[10:15], tiny_data.frames[10:15],
                      tiny_data.trajectories[10:15], {"fit": np.array([0, 1]), "val": np.array([2, 3, 4])})
    both = joined([half, other])
    assert len(both) == 15 and both.trajectories.shape[0] == 15
    np.testing.assert_array_equal(both.split("fit"), [0, 1, 2, 3, 4, 5, 10, 11])
    np.testing.assert_array_equal(both.split("val"), [6, 7, 8, 9, 12, 13, 14])
    np.testing.assert_array_equal(both.images[12], tiny_data.images[12])
    np.testing.assert_array_equal(both.frames[10], tiny_data.frames[10])
    assert joined([half]) is half
    other.splits = {"fit": np.array([0, 1])}
    with pytest.raises(ValueError, match=r"data set b: splits \['fit'\]; expected those of a"):
        joined([half, other], ["a", "b"])

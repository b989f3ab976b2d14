import numpy as np
import pytest

from icub_drake.perception.evaluation import evaluate, fig6_png, fit_tpgmms, markdown_table, pca3, reproduce, save_tpgmms


class ShiftedTruth:
    """An 'estimator' that returns the labels moved by 3 cm in x and turned by 0.2 rad, task flipped on
    the first test image: Table I's numbers are then known exactly."""

    def __init__(self, data):
        self.data = data

    def predict(self, images):
        idx = [int(np.flatnonzero((self.data.images == im).all((1, 2, 3)))[0]) for im in images]
        frames = self.data.frames[idx].copy()
        frames[:, :, 0] += 0.03
        frames[:, :, 2] += 0.2
        tasks = self.data.tasks[idx].copy()
        tasks[0] = 1 - tasks[0]
        return {"frames": frames, "tasks": tasks, "fc2": np.zeros((len(idx), 4))}


def test_table_one_task_accuracy_and_trajectory_error(tiny_data):
    results, extras = evaluate(ShiftedTruth(tiny_data), tiny_data, "test")
    n = len(tiny_data.split("test"))
    np.testing.assert_allclose(results["position_ame_m"], [0.03] * 4, atol=1e-12)
    np.testing.assert_allclose(results["angle_ame_rad"], [0.2] * 4, atol=1e-12)
    assert results["task_accuracy"] == pytest.approx((n - 1) / n) and results["n"] == n
    # The tiny set's trajectories are straight lines between frames 1 and 3: the TP-GMM reproduces them
    # closely from the true frames, and a 3 cm shift of every frame moves the reproduction by about 3 cm.
    assert results["trajectory_ame_true_frames_m"] < 0.01
    assert 0.015 < results["trajectory_ame_m"] < 0.06
    assert set(extras["models"]) == {"wipe", "sweep"} and extras["frame_z"] == pytest.approx(-0.03)
    table = markdown_table(results, "shifted truth")
    assert "| position AME (m) | 0.0300 | 0.0300 | 0.0300 | 0.0300 |" in table
    assert "| paper, rad | 1.3234 | 0.5486 | 0.4142 | 0.7621 |" in table


def test_tpgmms_use_the_fit_split_and_save(tiny_data, tmp_path):
    models, frame_z, used = fit_tpgmms(tiny_data, n_demos=70)
    fit = set(tiny_data.split("fit"))
    assert all(set(u) <= fit and (tiny_data.tasks[u] == k).all() for k, u in enumerate(used.values()))
    traj = reproduce(models, frame_z, tiny_data.tasks[:2], tiny_data.frames[:2])
    assert traj.shape == (2, 200, 3)
    save_tpgmms(tmp_path / "m.npz", models, frame_z, used)
    with np.load(tmp_path / "m.npz") as z:
        assert z["wipe_means"].shape == (4, 5, 4) and float(z["frame_z"]) == pytest.approx(frame_z)


def test_pca3_keeps_the_main_directions():
    rng = np.random.default_rng(0)
    latent = rng.normal(size=(200, 3)) * [5.0, 2.0, 1.0]
    basis = np.linalg.qr(rng.normal(size=(10, 3)))[0]
    p = pca3(latent @ basis.T + 7.0)
    np.testing.assert_allclose(p.var(0), latent.var(0), rtol=0.02)
    assert fig6_png({"x": latent}, np.arange(200) % 2)[:4] == b"\x89PNG"

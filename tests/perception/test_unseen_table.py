"""The shipped network on a table it never saw: a picture given by path (slate-blue planks with light
joints, unlike every built-in texture and the white top it was trained on). The first look reads the task
right and the frames land on the dirt."""

import numpy as np
import pytest

from icub_drake.config import DEFAULT_CHECKPOINT, scenario_from_dict, scenario_to_dict
from icub_drake.dirt.sampling import episode_dirt


@pytest.fixture(scope="module")
def planks(tmp_path_factory, scenario):
    import cv2

    n = 256
    v = np.arange(n)[:, None] * np.ones((1, n))
    board = (v // 32) % 2
    rgb = np.where(board[..., None] > 0, [118, 136, 164], [150, 168, 192]).astype(float)
    rgb[(v % 32) < 2] = [225, 225, 220]  # the joints between boards
    rgb += np.random.default_rng(0).normal(0, 4, rgb.shape)  # the grain
    path = tmp_path_factory.mktemp("texture") / "planks.png"
    cv2.imwrite(str(path), cv2.cvtColor(np.clip(rgb, 0, 255).astype(np.uint8), cv2.COLOR_RGB2BGR))
    data = scenario_to_dict(scenario)
    data["appearance"] |= {"table_texture": str(path), "texture_size_m": 0.3}
    return scenario_from_dict(data)


@pytest.mark.parametrize("task", ["wipe", "sweep"])
def test_the_first_look_at_a_table_never_seen_reads_the_task_and_lands_on_the_dirt(planks, task):
    from icub_drake.eye_view import EyeView
    from icub_drake.perception.estimator import load_estimator

    estimator, view = load_estimator(DEFAULT_CHECKPOINT), EyeView(planks, lentil_pool=60)
    table = view.render(None).astype(int)
    assert table[150:200, 100:250, 2].mean() > table[150:200, 100:250, 0].mean() + 15  # the blue planks show
    distances = []
    for seed in (100, 101, 102, 103):
        spec = episode_dirt(task, seed=seed)
        read, frames = estimator(view.render(spec))
        dirt = spec.lentils if task == "sweep" else np.concatenate(spec.scribble.strokes)
        nearest = [float(np.linalg.norm(dirt - f[:2], axis=1).min()) for f in frames]
        assert read == task, (seed, read)
        assert nearest[1] < 0.05, (seed, np.round(nearest, 3))  # the intermediate frame on the dirt
        distances += nearest
    # On the plain table the same seeds' frames lie a mean 2.7 cm from the nearest dirt (a wipe's first and
    # last frames sit at its strokes' ends, a sweep's last at the edge); on the planks 3.7 cm.
    assert np.mean(distances) < 0.05, np.round(distances, 3)

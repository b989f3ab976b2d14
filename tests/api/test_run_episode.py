"""`icub_drake.run_episode` and `EpisodeResult`: the Python entry point, and the README's example run as written."""

import json
import re

import numpy as np
import pytest

import icub_drake
from icub_drake.config import REPO_ROOT
from icub_drake.dirt.spec import DirtSpec, Scribble

STROKE = np.array([[-0.23, 0.11], [-0.22, 0.13], [-0.21, 0.15]])


def small_scribble() -> dict:
    return {"task": "wipe", "scribble": {"strokes": [STROKE.tolist()], "width": 0.006}}


def test_a_wipe_with_the_teachers_frames_returns_typed_results_and_writes_nothing():
    result = icub_drake.run_episode("wipe", dirt=small_scribble(), frames="truth", passes=1)
    assert result.task == "wipe" and result.status == "complete" and result.out is None
    assert len(result.cleaned) == 1 and result.cleaned[0] > 0.9 and result.success
    assert result.task_predicted == ["wipe"] and result.passes_used == 1
    assert result.metrics["passes"][0]["ink_removed_fraction"] == result.cleaned[0]
    assert len(result.looks) == 1 and result.looks[0].shape == (240, 320, 3) and result.looks[0].dtype == np.uint8


def test_any_callable_reads_the_image_and_the_run_folder_is_written_only_when_asked(tmp_path):
    seen = []

    def fixed_stroke(image):
        seen.append(image.shape)
        return "wipe", np.c_[STROKE, np.zeros(3)]

    out = tmp_path / "run"
    result = icub_drake.run_episode("wipe", dirt=DirtSpec("wipe", scribble=Scribble((STROKE,), 0.006)),
                                    frames=fixed_stroke, passes=1, out=out, video=False, replay=False)
    assert seen == [(240, 320, 3)] and result.out == out
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["passes"][0]["frames_predicted"] == np.round(np.c_[STROKE, np.zeros(3)], 5).tolist()
    with pytest.raises(ValueError, match="holds an earlier run"):
        icub_drake.run_episode("wipe", dirt=small_scribble(), frames=fixed_stroke, passes=1, out=out)


def test_an_appearance_drawn_from_the_seed_is_what_the_eye_sees():
    def look(appearance):
        result = icub_drake.run_episode("wipe", dirt=small_scribble(), frames=lambda image: ("none", np.zeros((3, 3))),
                                        passes=1, video=False, replay=False, appearance=appearance, seed=0)
        return result.looks[0].astype(float)

    plain, textured = look("plain"), look("texture")  # seed 0 draws the wood texture
    table = plain.min(axis=2) > 200  # the plain top is near white; the drawn texture is not
    assert table.mean() > 0.2
    assert np.abs(textured - plain)[table].mean() > 20, np.abs(textured - plain)[table].mean()


@pytest.mark.parametrize("kwargs, message", [
    ({"task": "mop"}, r"task = 'mop'; expected one of wipe, sweep"),
    ({"task": "wipe", "frames": "magic"}, r"frames = 'magic'; expected one of cnn, truth, blind, paper or a callable"),
    ({"task": "sweep", "dirt": small_scribble()}, r"dirt holds a 'wipe' spec but task is 'sweep'"),
    ({"task": "wipe", "dirt": 3}, r"dirt = 3; expected a DirtSpec, a dict"),
    ({"task": "wipe", "passes": 0}, r"passes = 0"),
    ({"task": "wipe", "appearance": "marble"}, r"marble"),
])
def test_bad_arguments_are_refused_with_what_was_expected(kwargs, message):
    task = kwargs.pop("task")
    with pytest.raises((ValueError, TypeError), match=message):
        icub_drake.run_episode(task, **{"frames": "truth", **kwargs})


def test_the_readmes_python_examples_run_as_written():
    readme = (REPO_ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", readme, re.S)
    assert len(blocks) == 2 and "run_episode" in blocks[0] and "CleanTableEnv" in blocks[1]
    first: dict = {}
    exec(compile(blocks[0], "README.md", "exec"), first)  # noqa: S102 - the project's own README
    assert isinstance(first["result"], icub_drake.EpisodeResult) and first["result"].status == "complete"
    whole = first["whole"]  # the whole table: the scenario's both arms and the whole table's network
    assert whole.status == "complete" and whole.metrics["passes"][0]["arm_contacts"] == 0 and whole.cleaned[0] > 0.5
    second: dict = {}
    exec(compile(blocks[1], "README.md", "exec"), second)  # noqa: S102
    assert second["info"]["status"] == "complete" and second["info"]["cleaned"] > 0.9

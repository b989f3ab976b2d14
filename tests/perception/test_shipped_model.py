"""The shipped estimator (models/estimator/) on images these tests render: EyeView + sampled dirt, labelled
by the scripted teacher's plan (`devdata`). Tolerances (stated in models/estimator/README.md): every task
right; every sweep frame within 3 cm; every frame within 10 cm; mean position error over the set ≤ 3 cm
(2.0 cm when shipped; the test split's mean is 1.7 cm, see models/estimator/README.md). A wipe's frames
get the looser bound: the intermediate frame lies where the middle stroke is at mid-time, which the
demonstrator's speed changes move by a centimetre or two."""

from pathlib import Path

import numpy as np
import pytest

from icub_drake.learning.metrics import frame_errors

from devdata import TASKS, dev_sample  # tests/perception is on sys.path (pytest prepend mode)

SHIPPED = Path(__file__).resolve().parents[2] / "models" / "estimator" / "default.safetensors"


@pytest.fixture(scope="module")
def rendered():
    from icub_drake.eye_view import EyeView

    view = EyeView()
    return [dev_sample(view, i, seed=20261212) for i in range(8)]


def test_shipped_estimator_gets_task_and_frames(rendered):
    from icub_drake.perception import load_estimator

    est = load_estimator(SHIPPED)
    assert est.arch.name == "default" and SHIPPED.stat().st_size <= 20e6
    pos_errs = []
    for image, task, frames, _ in rendered:
        pred_task, pred = est(image)
        assert pred_task == TASKS[task]
        pos, _ = frame_errors(pred, frames)
        pos_errs.append(pos)
        if TASKS[task] == "sweep":
            assert pos.max() <= 0.03, (pred.round(3).tolist(), frames.round(3).tolist())
        assert pos.max() <= 0.10, (pred.round(3).tolist(), frames.round(3).tolist())
    assert np.mean(pos_errs) <= 0.03, np.round(pos_errs, 3).tolist()
    assert (SHIPPED.parent / "tpgmm.npz").exists()

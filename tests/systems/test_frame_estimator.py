"""FrameEstimator alone, with FixValue/Eval: one look per pass, latched between looks, the clean check."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.sensors import ImageRgba8U

from icub_drake.systems.frame_estimator import FrameEstimator, pack_task_frames, unpack_task_frames


class CountingEstimator:
    """Reads the image's mean red level into x1, so the test sees which image was looked at."""

    def __init__(self):
        self.calls = 0

    def __call__(self, rgb):
        self.calls += 1
        assert rgb.shape == (240, 320, 3) and rgb.dtype == np.uint8
        frames = np.zeros((3, 3))
        frames[0, 0] = rgb[:, :, 0].mean()
        return ("sweep" if rgb[:, :, 2].mean() > 100 else "wipe"), frames


def image(red, blue=0):
    img = ImageRgba8U(320, 240)
    img.mutable_data[:, :, 0] = red
    img.mutable_data[:, :, 2] = blue
    img.mutable_data[:, :, 3] = 255
    return img


def test_looks_once_per_pass_and_latches_between_looks():
    estimator = CountingEstimator()
    system = FrameEstimator(estimator, pass_period=10.0)
    context = system.CreateDefaultContext()
    system.GetInputPort("rgb_image").FixValue(context, image(50))
    simulator = Simulator(system, context)
    simulator.Initialize()  # the first look
    task, frames = unpack_task_frames(system.GetOutputPort("task_frames").Eval(context))
    assert (task, frames[0, 0], estimator.calls) == ("wipe", 50.0, 1)
    system.GetInputPort("rgb_image").FixValue(context, image(120, blue=200))
    simulator.AdvanceTo(9.9)  # the image changed, but nobody looks until the next pass
    assert unpack_task_frames(system.GetOutputPort("task_frames").Eval(context))[1][0, 0] == 50.0
    for _ in range(5):
        system.GetOutputPort("task_frames").Eval(context)  # reading the port never runs the network
    assert estimator.calls == 1
    simulator.AdvanceTo(10.1)
    task, frames = unpack_task_frames(system.GetOutputPort("task_frames").Eval(context))
    assert (task, frames[0, 0], estimator.calls) == ("sweep", 120.0, 2)


def test_task_frames_pack_round_trip_and_errors():
    frames = np.arange(9.0).reshape(3, 3)
    task, again = unpack_task_frames(pack_task_frames("sweep", frames))
    assert task == "sweep" and np.array_equal(again, frames)
    with pytest.raises(ValueError, match="task 'mop'"):
        pack_task_frames("mop", frames)
    with pytest.raises(ValueError, match=r"frames have shape \(2, 3\)"):
        pack_task_frames("wipe", frames[:2])
    with pytest.raises(ValueError, match="pass_period"):
        FrameEstimator(CountingEstimator(), pass_period=0.0)


def test_a_look_that_sees_a_clean_table_latches_nothing_and_keeps_the_frames():
    estimator = CountingEstimator()
    clean = {"now": False}
    system = FrameEstimator(estimator, pass_period=10.0, clean_check=lambda rgb: clean["now"])
    context = system.CreateDefaultContext()
    system.GetInputPort("rgb_image").FixValue(context, image(50))
    simulator = Simulator(system, context)
    simulator.Initialize()
    assert unpack_task_frames(system.GetOutputPort("task_frames").Eval(context))[0] == "wipe"
    clean["now"] = True
    simulator.AdvanceTo(10.1)
    task, frames = unpack_task_frames(system.GetOutputPort("task_frames").Eval(context))
    assert (task, frames[0, 0], estimator.calls) == ("none", 50.0, 1)  # the network was not asked
    assert unpack_task_frames(pack_task_frames("none", frames))[0] == "none"

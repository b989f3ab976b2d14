"""The factory of who reads the image, and the episode's task reading (`EpisodeTask`)."""

import numpy as np
import pytest

from icub_drake.estimators import EpisodeTask, make_estimator
from icub_drake.simulate import DEFAULT_CHECKPOINT

FRAMES = np.arange(9.0).reshape(3, 3)


class Scripted:
    """A stand-in network whose `read` gives these task probabilities (wipe, sweep) look by look."""

    def __init__(self, *probs):
        self.probs = list(probs)

    def read(self, rgb):
        return np.array(self.probs.pop(0)), FRAMES + len(self.probs)


def test_one_unsure_look_does_not_outvote_a_sure_first_look():
    reader = EpisodeTask(Scripted([0.001, 0.999], [0.95, 0.05], [0.9, 0.1]))
    tasks, own = [], []
    for _ in range(3):
        tasks.append(reader(None)[0])
        own.append(reader.look_task)
    assert tasks == ["sweep", "sweep", "sweep"] and own == ["sweep", "wipe", "wipe"]


def test_later_looks_that_agree_overturn_an_unsure_first_look_and_the_frames_are_each_looks_own():
    reader = EpisodeTask(Scripted([0.4, 0.6], [0.9, 0.1], [0.9, 0.1]))
    first, second, third = reader(None), reader(None), reader(None)
    assert (first[0], second[0], third[0]) == ("sweep", "wipe", "wipe")
    np.testing.assert_array_equal(first[1], FRAMES + 2)
    np.testing.assert_array_equal(third[1], FRAMES)


def test_no_look_is_certain():
    # A first look of probability 1 would fix the task for good; the floor leaves later looks a say.
    # (Look 1 floored: log 1e-6 against wipe; each later look adds log 1e-4 against sweep.)
    reader = EpisodeTask(Scripted([0.0, 1.0], [1 - 1e-4, 1e-4], [1 - 1e-4, 1e-4]))
    assert [reader(None)[0] for _ in range(3)] == ["sweep", "sweep", "wipe"]


@pytest.mark.skipif(not DEFAULT_CHECKPOINT.is_file(), reason="the shipped estimator is not here")
def test_the_factory_gives_a_network_an_episode_task_unless_asked_per_look(scenario):
    reader, uses_dirt = make_estimator("cnn", "sweep", scenario, 0)
    assert isinstance(reader, EpisodeTask) and not uses_dirt
    per_look, _ = make_estimator("cnn", "sweep", scenario, 0, task_per_look=True)
    assert not isinstance(per_look, EpisodeTask) and hasattr(per_look, "read")
    with pytest.raises(ValueError, match="expected one of"):
        make_estimator("oracle", "sweep", scenario, 0)


def test_where_both_arms_work_the_cnn_reads_with_the_whole_tables_network(scenario):
    from icub_drake.config import WHOLE_TABLE_CHECKPOINT, load_scenario
    from icub_drake.perception.checkpoint import read_metadata

    def weights(reader):  # how the network a reader holds was trained (its checkpoint's metadata)
        while not hasattr(reader, "metadata"):
            reader = getattr(reader, "network", None) or reader.estimator
        return reader.metadata["training"]

    readers, _ = make_estimator("cnn", "wipe", load_scenario("both_arms"), 0)
    assert {side: weights(r) for side, r in readers.items()} == dict.fromkeys(
        ("right", "left"), read_metadata(WHOLE_TABLE_CHECKPOINT)["training"])
    right_arm, _ = make_estimator("cnn", "wipe", scenario, 0)
    assert weights(right_arm) == read_metadata(DEFAULT_CHECKPOINT)["training"]
    other, _ = make_estimator("cnn", "wipe", load_scenario("both_arms"), 0, checkpoint=DEFAULT_CHECKPOINT)
    assert weights(other["left"]) == read_metadata(DEFAULT_CHECKPOINT)["training"]
    from icub_drake.evaluate import CampaignConfig  # a campaign's default follows its scenario too

    assert CampaignConfig(tasks=("wipe",), episodes=1, scenario="both_arms").checkpoint == str(WHOLE_TABLE_CHECKPOINT)
    assert CampaignConfig(tasks=("wipe",), episodes=1).checkpoint == str(DEFAULT_CHECKPOINT)

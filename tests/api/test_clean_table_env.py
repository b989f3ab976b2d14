"""`CleanTableEnv`: gymnasium's own checker, a random-action rollout and the CNN as a policy."""

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import icub_drake
from icub_drake.clean_table_env import cnn_policy
from icub_drake.robot.pass_plan import PassTiming

SHORT = PassTiming(look=0.2, approach=1.5, descend=0.6, lift=0.4, ret=1.0, max_path=2.0)
SCRIBBLE = {"task": "wipe", "scribble": {"strokes": [[[-0.23, 0.11], [-0.22, 0.13], [-0.21, 0.15]]], "width": 0.006}}


@pytest.fixture(scope="module")
def env():
    env = icub_drake.CleanTableEnv(task="wipe", max_passes=2, timing=SHORT)
    yield env
    env.close()


def test_it_passes_gymnasiums_env_checker(env):
    check_env(env, skip_render_check=True)


def test_a_random_action_rollout_ends_within_the_pass_limit(env):
    env.action_space.seed(0)
    image, info = env.reset(seed=1)
    assert env.observation_space.contains(image) and info["task_true"] == "wipe"
    total, steps, done = 0.0, 0, False
    while not done:
        image, reward, terminated, truncated, info = env.step(env.action_space.sample())
        total, steps, done = total + reward, steps + 1, terminated or truncated
        assert env.observation_space.contains(image) and -1e-9 <= info["cleaned"] <= 1.0
    assert steps <= 2 and total == pytest.approx(info["cleaned"])
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(env.action_space.sample())


def test_the_cnn_as_a_policy_wipes_a_scribble_and_the_reward_is_the_gain(env):
    policy = cnn_policy()
    image, _ = env.reset(options={"dirt": SCRIBBLE})
    image, reward, terminated, truncated, info = env.step(policy(image))
    assert info["task_predicted"] == "wipe" and reward == pytest.approx(info["cleaned"]) and reward > 0.5


def test_a_reset_seed_draws_the_dirt_as_simulate_does():
    from icub_drake.dirt.sampling import sample_dirt

    env = icub_drake.CleanTableEnv(task="sweep", timing=SHORT)
    env.reset(seed=7)
    expected = sample_dirt(np.random.default_rng(7), "sweep").lentils
    assert np.array_equal(env._episode.spec.lentils, expected)


def test_a_random_appearance_is_drawn_from_the_reset_seed_as_simulate_draws_it():
    from icub_drake.appearance import episode_scene
    from icub_drake.config import load_scenario

    env = icub_drake.CleanTableEnv(task="wipe", timing=SHORT, appearance="texture")
    image, _ = env.reset(seed=0, options={"dirt": SCRIBBLE})
    assert env.scenario == episode_scene(load_scenario("default"), "texture", 0)
    assert env.scenario.appearance.table_texture == "wood"  # seed 0's draw
    plain, _ = icub_drake.CleanTableEnv(task="wipe", timing=SHORT).reset(seed=0, options={"dirt": SCRIBBLE})
    assert np.abs(image.astype(float) - plain).mean() > 10  # the wood is what the eye sees
    assert not env._clean(image)  # and its clean check still sees the ink on it


@pytest.mark.parametrize("action, message", [
    ({"task": 2, "frames": np.zeros((3, 3))}, r"action\['task'\] = 2"),
    ({"task": 0, "frames": np.zeros((2, 3))}, r"action\['frames'\] has shape \(2, 3\)"),
    ({"task": 0}, "expected a dict with 'task'"),
])
def test_a_malformed_action_is_refused(env, action, message):
    env.reset(options={"dirt": SCRIBBLE})
    with pytest.raises(ValueError, match=message):
        env.step(action)


def test_bad_settings_are_refused():
    with pytest.raises(ValueError, match="task = 'mop'"):
        icub_drake.CleanTableEnv(task="mop")
    with pytest.raises(ValueError, match="max_passes = 0"):
        icub_drake.CleanTableEnv(max_passes=0)
    with pytest.raises(ValueError, match="marble"):
        icub_drake.CleanTableEnv(appearance="marble")


def test_the_cnn_policy_of_an_env_reads_its_image_from_the_default_head_whatever_the_reset_drew():
    from icub_drake.config import load_scenario
    from icub_drake.perception.canonical_view import CanonicalView
    from icub_drake.perception.estimator import load_estimator

    env = icub_drake.CleanTableEnv(task="wipe", timing=SHORT, appearance="pose")
    image, _ = env.reset(seed=0, options={"dirt": SCRIBBLE})
    assert env.scenario.camera.eyes_tilt_deg != load_scenario().camera.eyes_tilt_deg
    network = load_estimator(icub_drake.config.DEFAULT_CHECKPOINT)
    _, expected = network(CanonicalView.of(env.scenario)(image))
    _, as_it_is = network(image)
    action = cnn_policy(env=env)(image)
    assert np.allclose(action["frames"], expected) and not np.allclose(action["frames"], as_it_is)
